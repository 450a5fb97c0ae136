/*
 * JSON output through libfyaml's document model and emitter (never printf), written
 * atomically. Numbers are emitted with 17 significant digits so values round-trip and
 * equal inputs give byte-identical files; non-finite numbers become null.
 */
#ifndef SS_JSON_H
#define SS_JSON_H

#include <stdint.h>

typedef struct ssJson ssJson;
typedef struct fy_node ssJsonNode;

ssJson *ssJson_Create(void);
void ssJson_Destroy(ssJson *j);
ssJsonNode *ssJson_Object(ssJson *j);
ssJsonNode *ssJson_Array(ssJson *j);
/* Frees a node that was built but never attached to the document (attached ones belong to it). */
void ssJson_FreeDetached(ssJsonNode *node);
void ssJson_SetRoot(ssJson *j, ssJsonNode *root);

/* Members of an object (key is copied). */
void ssJson_Set(ssJson *j, ssJsonNode *obj, const char *key, ssJsonNode *value);
void ssJson_SetNumber(ssJson *j, ssJsonNode *obj, const char *key, double v);
void ssJson_SetInt(ssJson *j, ssJsonNode *obj, const char *key, int64_t v);
void ssJson_SetString(ssJson *j, ssJsonNode *obj, const char *key, const char *s);
void ssJson_SetBool(ssJson *j, ssJsonNode *obj, const char *key, int v);

/* Elements of an array. */
void ssJson_Push(ssJson *j, ssJsonNode *arr, ssJsonNode *value);
void ssJson_PushNumber(ssJson *j, ssJsonNode *arr, double v);
void ssJson_PushString(ssJson *j, ssJsonNode *arr, const char *s);
ssJsonNode *ssJson_Number(ssJson *j, double v);
ssJsonNode *ssJson_String(ssJson *j, const char *s);

/** Writes the document as pretty JSON to path (through a temporary name, then rename).
 *  Returns 0 or -1 (errno set). */
int ssJson_WriteFile(ssJson *j, const char *path);

#endif
