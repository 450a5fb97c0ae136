/*
 * The core's own scenario sections described as key tables, as plugins describe their
 * parameters with ssParamDef: every key the parser accepts, with its kind, SI unit (UDUNITS
 * spelling, "1" for a unitless number), frame, bounds, default, enumerated values and the
 * table of the mapping it holds. One source of truth for three readers:
 *  - the parser (the files of scenario/) opens each mapping with its table, so the unknown-key message
 *    and its "did you mean" come from the table, enumerated values are read from it, and a
 *    key the parser reads but the table lacks (or the reverse) is an internal error of the
 *    parse (keymap.c), which the tests' scenarios would show;
 *  - `stagesep schema` (cli/cmd_schema.c) walks the tables to write the JSON Schema;
 *  - tests/scenario/test_keys.c checks the tables against the parser and the schema.
 * The tables live in scenario/keys.c; docs/scenario.md documents the same keys for people.
 */
#ifndef SS_SCENARIO_KEYS_H
#define SS_SCENARIO_KEYS_H

typedef enum ssKeyKind {
	SS_KEY_TEXT = 1, /* a string */
	SS_KEY_BOOL,     /* true or false */
	SS_KEY_REAL,     /* a number, bare SI or "value unit" */
	SS_KEY_INT,      /* a whole number */
	SS_KEY_ENUM,     /* one of `values`, in any case */
	SS_KEY_VECTOR,   /* three numbers [x, y, z] in `unit` */
	SS_KEY_BODY,     /* the name of a body of the scenario */
	SS_KEY_PAIR,     /* two body names [a, b] */
	SS_KEY_LIST,     /* a list of entries of kind `item` (mappings: `child` gives their keys) */
	SS_KEY_SECTION,  /* a mapping whose keys are `child` */
	SS_KEY_PLUGINS,  /* a list of plugin uses of `pluginKind`, their keys from the plugins */
	SS_KEY_PLUGIN,   /* one plugin use of `pluginKind` (the integrator) */
} ssKeyKind;

enum {
	SS_KEY_REQUIRED = 1u << 0,      /* the parser refuses the mapping without it */
	SS_KEY_DISPERSIBLE = 1u << 1,   /* a number (or each vector component) may be a dispersion */
	SS_KEY_MIN = 1u << 2,           /* minValue is a bound (inclusive) */
	SS_KEY_MIN_EXCLUSIVE = 1u << 3, /* minValue is a bound, itself excluded (> 0) */
	SS_KEY_MAX = 1u << 4,           /* maxValue is a bound (inclusive) */
	SS_KEY_ONE_OR_LIST = 1u << 5,   /* one entry, or a list of them (plugin_paths, relative) */
	SS_KEY_PERCENT = 1u << 6,       /* also "5 %" of the nominal (a dispersion's tol) */
	SS_KEY_VALUE_UNIT = 1u << 7,    /* in the unit of the value dispersed (no unit of its own) */
};

typedef struct ssKeyTable ssKeyTable;

typedef struct ssKeyDef {
	const char *name;
	ssKeyKind kind;
	ssKeyKind item;             /* SS_KEY_LIST: the kind of an entry */
	const char *unit;           /* SI, UDUNITS spelling; "1" unitless; NULL for what is not a
	                               quantity (text, names, counts) */
	const char *frame;          /* the frame a position, velocity, rate or attitude is in; NULL: none */
	unsigned flags;             /* SS_KEY_* */
	double minValue, maxValue;  /* with SS_KEY_MIN / SS_KEY_MIN_EXCLUSIVE / SS_KEY_MAX */
	int minItems, maxItems;     /* of a list or of ONE_OR_LIST's list; 0: no limit */
	const char *defaultText;    /* the default as a user reads it ("1 ms"); NULL: none or required */
	const char *const *values;  /* SS_KEY_ENUM: the canonical spellings, NULL-terminated */
	const ssKeyTable *child;    /* SS_KEY_SECTION, or SS_KEY_LIST of mappings */
	const char *alias;          /* another spelling the parser accepts ("ix" for "Ix"), or NULL */
	int pluginKind;             /* SS_KEY_PLUGINS / SS_KEY_PLUGIN: an ssPluginKind */
	const char *doc;            /* what it is, for people (the schema's description) */
} ssKeyDef;

/* How a table's variants are chosen. */
typedef enum ssKeySelect {
	SS_SELECT_NONE = 0,
	SS_SELECT_BY_VALUE, /* the value of selectKey (any case) names the variant: a part's shape */
	SS_SELECT_BY_LIMIT, /* the variant's required key present (a requirement's limit key); a
	                       variant without one is chosen by selectKey or the name (no_contact) */
} ssKeySelect;

struct ssKeyTable {
	const char *name;  /* the table's name ("time", "body", "part.sphere"): for messages and tests */
	const char *doc;
	const ssKeyDef *keys;
	int count;
	/* variants: the keys one kind of entry adds to these (a part's shape, a requirement's kind) */
	ssKeySelect select;
	const char *selectKey;
	const ssKeyTable *const *variants;
	int variantCount;
	const char *selectValue;          /* of a variant: the value that selects it ("sphere") */
	const char *const *atMostOneOf;   /* NULL-terminated keys of which at most one may be given */
	int open;                         /* more keys than these are read (a plugin use's parameters) */
};

/* The tables the parser opens (keys.c). */
extern const ssKeyTable ssKeys_Scenario;
extern const ssKeyTable ssKeys_Time;
extern const ssKeyTable ssKeys_OutputWindow;
extern const ssKeyTable ssKeys_Body;
extern const ssKeyTable ssKeys_Inertia;
extern const ssKeyTable ssKeys_Initial;
extern const ssKeyTable ssKeys_Part;
extern const ssKeyTable ssKeys_Contact;
extern const ssKeyTable ssKeys_Coning;
extern const ssKeyTable ssKeys_Requirement;
extern const ssKeyTable ssKeys_MonteCarlo;
extern const ssKeyTable ssKeys_Dispersion;
extern const ssKeyTable ssKeys_TableFile;
extern const ssKeyTable ssKeys_Atol;
extern const ssKeyTable ssKeys_PluginUse;
extern const ssKeyTable ssKeys_Integrator;

/** The key named name (or with that alias) of t, or NULL. */
const ssKeyDef *ssKeys_Find(const ssKeyTable *t, const char *name);
/** The number of an SS_KEY_ENUM key's values. */
int ssKeys_ValueCount(const ssKeyDef *k);
/** The index of text among an SS_KEY_ENUM key's values in any case, or -1. */
int ssKeys_ValueIndex(const ssKeyDef *k, const char *text);
/** The variant of t whose selectValue is value (any case), or NULL. */
const ssKeyTable *ssKeys_Variant(const ssKeyTable *t, const char *value);

#endif
