/*
 * Private to the scenario parser (the .c files of core/src/scenario/): the parse context, the key map, the
 * dispersion record being read, and the functions the parser's files share. Nothing outside
 * scenario/ includes this; the parser's interface is scenario/scenario.h.
 */
#ifndef SS_SCENARIO_PARSE_H
#define SS_SCENARIO_PARSE_H

#include <setjmp.h>
#include <stddef.h>
#include <stdint.h>

#include "scenario/keys.h"
#include "scenario/scenario.h"
#include "scenario/ytree.h"
#include "util/hash.h"
#include "util/spelling.h"
#include "util/strset.h"

#define PATH_LEN 320
#define SS_PI 3.14159265358979323846
#define MAX_ASKED 128
#define SS_TABLE_MAX_BYTES (64u << 20) /* a CSV table file: 64 MiB (millions of rows) */

#define MAP_OPEN_DEPTH 64 /* mappings open at once: the nesting depth of the scenario's sections */

typedef struct P {
	const char *file;
	ssDiag *diag;
	ssScenario *s;
	ssRegistry *reg;
	int dispCap;
	/* where each dispersion's number was parsed into, until resolveDispersionTargets turns
	 * them into ssValueAddress (index paths) after the parse */
	const double **dispSlots;
	int dispSlotCap;
	int anyGeometry;
	ssStrSet instanceNames; /* explicit + assigned, for uniqueness */
	ssStrSet nextSuffix;    /* plugin name -> the next default-name suffix to try */
	const ssYNode *top;     /* the top-level mapping: where a missing top-level key is reported */
	int strictUnits;        /* a bare number for a dimensional value is an error, not a warning */
	ssYNode atolNode;       /* integrator.atol as the plugin sees it when given per state */
	char atolText[40];
	/* the mappings opened and not yet closed, innermost last: an allocation failure jumps
	 * out of their frames, and mapReleaseOpen frees what they hold */
	struct Map *openMaps[MAP_OPEN_DEPTH];
	int openMapCount;
} P;

typedef struct MapEntry {
	const char *key;
	ssYNode *k, *v;
	int used;
	int merged;
	uint64_t hash;
} MapEntry;

/* Keys are found through a hash index once a mapping has more than a few of them: the
 * duplicate-key check of a 200 000-key mapping took 115 s pairwise. */
#define MAP_LINEAR_KEYS 16

typedef struct Map {
	ssYNode *node;
	int n, cap;
	MapEntry *e;
	int *slots;      /* open addressing: entry index + 1, 0 empty; NULL while n <= MAP_LINEAR_KEYS */
	size_t slotCap;  /* a power of two, at least 2 n */
	const char *asked[MAX_ASKED];
	int nasked;
	char path[PATH_LEN];
	int ok;
	/* the key tables of this mapping (scenario/keys.h): the section's, and a variant's once
	 * chosen (a part's shape); their keys are asked for when the map opens, so the
	 * unknown-key message lists them */
	const ssKeyTable *tables[2];
	int tableCount;
	const char *undescribed[4]; /* keys the parser asked for that no table describes */
	int undescribedCount;
} Map;

typedef struct Disp {
	int present;
	ssDistKind kind;
	double sd, halfWidth, lo, hi; /* lo/hi NAN when not given */
	double sigma;                 /* sigma level of tol (1 for uniform and fixed) */
	int shared;
	const char *group;
	double rho;
	ssSourceLoc loc;
	ssYNode *node;
	char unit[32];    /* as written with the nominal (displayUnit) */
	double unitScale;
} Disp;

typedef enum DispRule {
	DISP_NO = 0,          /* not a dispersible value here */
	DISP_YES = 1,
	DISP_NO_FLAG = 2,     /* the plugin flags the parameter NO_DISPERSION */
	DISP_NOT_REAL = 3,    /* INT/BOOL/...: only real numbers disperse */
} DispRule;

/* keymap.c */
/** Where an allocation failure of the parse on this thread jumps to (NULL: none). */
void setOutOfMemoryTarget(jmp_buf *target);
/** Jumps to the parse's out-of-memory target: the allocation that failed is not returned.
 *  Called only inside a parse (there always is a target). */
void outOfMemory(void);
__attribute__((format(printf, 3, 4))) void spf(char *buf, size_t size, const char *fmt, ...);
/** calloc and strdup whose failure jumps to the out-of-memory target (never NULL). */
void *xcalloc(size_t n, size_t size);
char *xstrdup(const char *s);
void joinList(char *buf, size_t size, const char *const *items, int n);
__attribute__((format(printf, 4, 5))) void perr(P *p, const ssYNode *n, const char *path,
                                                        const char *fmt, ...);
__attribute__((format(printf, 4, 5))) void pwarn(P *p, const ssYNode *n, const char *path,
                                                         const char *fmt, ...);
ssSourceLoc locOf(const ssYNode *n);
const char *kindName(const ssYNode *n);
void joinPath(char *out, const char *base, const char *key);
void indexPath(char *out, const char *base, int i);
MapEntry *mapFindEntry(Map *m, const char *key);
/** Opens node as a mapping whose keys keys describes (NULL: none, as the integrator's
 *  stand-in map); reports when it is not a mapping. */
int mapOpen(P *p, Map *m, ssYNode *node, const char *path, const char *what, const ssKeyTable *keys);
/** Adds the keys of a variant of the map's table (a part's shape, a requirement's kind). */
void mapUseVariant(Map *m, const ssKeyTable *variant);
void mapAsk(Map *m, const char *key);
/** "what {key, key, ...}" with the keys of t: how mapOpen names a section it expected. */
const char *tableWhat(char *buf, size_t size, const char *what, const ssKeyTable *t);
/** The description of key in the map's tables (by name or alias), or NULL. */
const ssKeyDef *mapKey(const Map *m, const char *key);
ssYNode *mapGetValue(Map *m, const char *key);
void mapClose(P *p, Map *m, const char *context);
/** After an allocation failure: frees what the mappings still open hold. */
void mapReleaseOpen(P *p);

/* values.c */
int isScalar(const ssYNode *v);
int getString(P *p, ssYNode *v, const char *path, const char **out);
int isIdentifier(const char *s);
int getBool(P *p, ssYNode *v, const char *path, int *out);
int isDispersionMap(ssYNode *v);
int getNumber(P *p, ssYNode *v, const char *path, const char *unit, double *out);
int getNumberAs(P *p, ssYNode *v, const char *path, const char *unit, double *out, int checkBare);
/* A bare non-zero number where the SI unit is dimensional (values.c). */
int isBareNumber(ssYNode *v, const char *unit, double x);
void formatBounds(char *buf, size_t size, double lo, double hi, int loExclusive, const char *unit);
int checkBounds(P *p, ssYNode *v, const char *path, const char *name, double x, double lo,
                       double hi, int loExclusive, const char *unit);
/* The SI unit a key is read in, from its table ("1" for a count or text). */
const char *keyUnit(const ssKeyDef *k);
/* checkBounds with the bounds of key k's table; name: as the user wrote it (an alias). */
int checkKeyBounds(P *p, ssYNode *v, const char *path, const char *name, const ssKeyDef *k, double x);
/* The number at key of m in its table's unit, checked against its table's bounds:
 * 1 when absent (or null), 0 read, -1 refused (after a message). */
int getKeyNumber(P *p, Map *m, const char *key, const char *path, double *out);

/* dispersion.c */
int parseReal(P *p, ssYNode *v, const char *path, const char *unit, DispRule rule,
                     const char *noDispWhy, double *nominal, Disp *d);
/** After the parse: each dispersion's parsed slot as an address (ssDispersion.target); a
 *  slot found nowhere is an internal error, reported. */
void resolveDispersionTargets(P *p);
void addDispersion(P *p, const Disp *d, double *target, double nominal, const char *recPath,
                          int copy, double minV, double maxV, const char *errPath, const char *unit);

/* bodies.c */
extern const char *const kXYZ[3];
char *resolveFile(const char *dir, const char *name);
void parseBody(P *p, ssYNode *node, const char *path, ssBodyDef *b, int index);

/* tables.c */
int parseTable(P *p, ssYNode *v, const char *path, const char *unit, ssTable *t, double **store);

/* pluginuse.c */
int bodyIndex(P *p, ssYNode *v, const char *path, const char *name);
int nameTaken(P *p, const char *name);
void takeName(P *p, const char *name);
void parseModel(P *p, ssYNode *node, const char *listName, int index, ssPluginKind kind, ssPluginUse *u);
void parseIntegrator(P *p, ssYNode *v);

/* sections.c */
void parseTop(P *p, ssYNode *root);

#endif
