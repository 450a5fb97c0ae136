#include "report/jsonread.h"

#include <libfyaml.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct fy_document *ssJsonRead_File(const char *path)
{
	if (access(path, R_OK) != 0) return NULL; /* libfyaml would print its own complaint */
	struct fy_parse_cfg cfg;
	memset(&cfg, 0, sizeof cfg);
	cfg.flags = FYPCF_QUIET;
	return fy_document_build_from_file(&cfg, path);
}

void ssJsonRead_Free(struct fy_document *doc)
{
	if (doc) fy_document_destroy(doc);
}

struct fy_node *ssJsonRead_Root(struct fy_document *doc)
{
	return doc ? fy_document_root(doc) : NULL;
}

struct fy_node *ssJsonRead_Node(struct fy_node *n, const char *path)
{
	if (!n) return NULL;
	if (!path || !*path) return n;
	return fy_node_by_path(n, path, FY_NT, FYNWF_DONT_FOLLOW);
}

const char *ssJsonRead_String(struct fy_node *n, const char *path)
{
	struct fy_node *v = ssJsonRead_Node(n, path);
	if (!v || !fy_node_is_scalar(v)) return NULL;
	const char *s = fy_node_get_scalar0(v);
	if (!s) return NULL;
	/* a plain null (not the string "null", which the writer double-quotes) */
	if (strcmp(s, "null") == 0 && fy_node_get_style(v) == FYNS_PLAIN) return NULL;
	return s;
}

int ssJsonRead_Number(struct fy_node *n, const char *path, double *v)
{
	*v = NAN;
	const char *s = ssJsonRead_String(n, path);
	if (!s || !*s) return 0;
	char *end = NULL;
	double x = strtod(s, &end);
	if (end == s || *end) return 0;
	*v = x;
	return 1;
}

int ssJsonRead_Count(struct fy_node *seq)
{
	if (!seq || !fy_node_is_sequence(seq)) return 0;
	return fy_node_sequence_item_count(seq);
}

struct fy_node *ssJsonRead_Item(struct fy_node *seq, int i)
{
	if (!seq || !fy_node_is_sequence(seq)) return NULL;
	return fy_node_sequence_get_by_index(seq, i);
}

int ssJsonRead_IsObject(struct fy_node *n, const char *path)
{
	struct fy_node *v = ssJsonRead_Node(n, path);
	return v && fy_node_is_mapping(v);
}

const char *ssJsonRead_NextKey(struct fy_node *map, void **iter, struct fy_node **value)
{
	if (!map || !fy_node_is_mapping(map)) return NULL;
	struct fy_node_pair *p = fy_node_mapping_iterate(map, iter);
	if (!p) return NULL;
	if (value) *value = fy_node_pair_value(p);
	struct fy_node *k = fy_node_pair_key(p);
	return k ? fy_node_get_scalar0(k) : NULL;
}
