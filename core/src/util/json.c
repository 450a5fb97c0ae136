#include "util/json.h"

#include <libfyaml.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/fsutil.h"

struct ssJson {
	struct fy_document *doc;
};

ssJson *ssJson_Create(void)
{
	ssJson *j = calloc(1, sizeof *j);
	if (!j) return NULL;
	j->doc = fy_document_create(NULL);
	if (!j->doc) {
		free(j);
		return NULL;
	}
	return j;
}

void ssJson_Destroy(ssJson *j)
{
	if (!j) return;
	fy_document_destroy(j->doc);
	free(j);
}

ssJsonNode *ssJson_Object(ssJson *j) { return fy_node_create_mapping(j->doc); }
ssJsonNode *ssJson_Array(ssJson *j) { return fy_node_create_sequence(j->doc); }
void ssJson_FreeDetached(ssJsonNode *node) { fy_node_free(node); }
void ssJson_SetRoot(ssJson *j, ssJsonNode *root) { fy_document_set_root(j->doc, root); }

ssJsonNode *ssJson_Number(ssJson *j, double v)
{
	char buf[40];
	if (!isfinite(v))
		snprintf(buf, sizeof buf, "null");
	else if (v == 0.0)
		snprintf(buf, sizeof buf, "0"); /* also folds -0 so files compare equal */
	else
		snprintf(buf, sizeof buf, "%.17g", v);
	return fy_node_create_scalar_copy(j->doc, buf, strlen(buf));
}

/* A string is built from a double-quoted YAML scalar, so that the emitter keeps it a JSON
 * string even when its text looks like a number ("1.0"). */
ssJsonNode *ssJson_String(ssJson *j, const char *s)
{
	if (!s) return fy_node_create_scalar_copy(j->doc, "null", 4);
	size_t n = strlen(s);
	char *q = malloc(6 * n + 3);
	if (!q) return NULL;
	char *o = q;
	*o++ = '"';
	for (const unsigned char *c = (const unsigned char *)s; *c; ++c) {
		if (*c == '"' || *c == '\\') {
			*o++ = '\\';
			*o++ = (char)*c;
		} else if (*c < 0x20) {
			o += sprintf(o, "\\x%02x", *c);
		} else {
			*o++ = (char)*c;
		}
	}
	*o++ = '"';
	*o = 0;
	/* the document keeps the text: hand the buffer over (freed with the document) */
	ssJsonNode *node = fy_node_build_from_malloc_string(j->doc, q, (size_t)(o - q));
	if (!node) free(q);
	return node;
}

void ssJson_Set(ssJson *j, ssJsonNode *obj, const char *key, ssJsonNode *value)
{
	ssJsonNode *k = ssJson_String(j, key);
	if (!k || !value) return;
	fy_node_mapping_append(obj, k, value);
}

void ssJson_SetNumber(ssJson *j, ssJsonNode *obj, const char *key, double v)
{
	ssJson_Set(j, obj, key, ssJson_Number(j, v));
}

void ssJson_SetInt(ssJson *j, ssJsonNode *obj, const char *key, int64_t v)
{
	char buf[32];
	snprintf(buf, sizeof buf, "%lld", (long long)v);
	ssJson_Set(j, obj, key, fy_node_create_scalar_copy(j->doc, buf, strlen(buf)));
}

void ssJson_SetString(ssJson *j, ssJsonNode *obj, const char *key, const char *s)
{
	ssJson_Set(j, obj, key, ssJson_String(j, s));
}

void ssJson_SetBool(ssJson *j, ssJsonNode *obj, const char *key, int v)
{
	const char *t = v ? "true" : "false";
	ssJson_Set(j, obj, key, fy_node_create_scalar_copy(j->doc, t, strlen(t)));
}

void ssJson_Push(ssJson *j, ssJsonNode *arr, ssJsonNode *value)
{
	(void)j;
	if (value) fy_node_sequence_append(arr, value);
}

void ssJson_PushNumber(ssJson *j, ssJsonNode *arr, double v) { ssJson_Push(j, arr, ssJson_Number(j, v)); }
void ssJson_PushString(ssJson *j, ssJsonNode *arr, const char *s) { ssJson_Push(j, arr, ssJson_String(j, s)); }

int ssJson_WriteFile(ssJson *j, const char *path)
{
	ssAtomicFile af;
	FILE *fp = ssAtomic_Open(&af, path);
	if (!fp) return -1;
	if (fy_emit_document_to_fp(j->doc, FYECF_MODE_JSON | FYECF_INDENT_2 | FYECF_WIDTH_INF, fp) != 0) {
		ssAtomic_Abort(&af);
		return -1;
	}
	return ssAtomic_Commit(&af);
}
