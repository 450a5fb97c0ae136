/* Reading the JSON files of a result folder (summary.json) through libfyaml. Paths are
 * "/key/key/0/key" (libfyaml's node paths). */
#ifndef SS_JSONREAD_H
#define SS_JSONREAD_H

struct fy_document;
struct fy_node;

/** Parses a JSON (or YAML) file; NULL when missing or invalid. */
struct fy_document *ssJsonRead_File(const char *path);
void ssJsonRead_Free(struct fy_document *doc);
struct fy_node *ssJsonRead_Root(struct fy_document *doc);

/** The node at path under n, or NULL. */
struct fy_node *ssJsonRead_Node(struct fy_node *n, const char *path);
/** Number at path: 1 when found and numeric, 0 otherwise (*v = NaN for null or missing). */
int ssJsonRead_Number(struct fy_node *n, const char *path, double *v);
/** Scalar text at path, or NULL (null counts as NULL). Valid while the document lives. */
const char *ssJsonRead_String(struct fy_node *n, const char *path);
/** Item count of a sequence (0 when not one) and its items. */
int ssJsonRead_Count(struct fy_node *seq);
struct fy_node *ssJsonRead_Item(struct fy_node *seq, int i);
/** 1 when the node at path is a mapping. */
int ssJsonRead_IsObject(struct fy_node *n, const char *path);
/** Keys of a mapping: iterate with *iter = NULL first; NULL at the end. */
const char *ssJsonRead_NextKey(struct fy_node *map, void **iter, struct fy_node **value);

#endif
