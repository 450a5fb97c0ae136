#include "plugin/registry.h"

#include <dirent.h>
#include <dlfcn.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util/grow.h"

/* Sizes of the ABI 1.0 structs. A plugin built for ABI 1.0 knows no strides: it reads the
 * bodies, contacts and constraint rows with these element sizes. The host passes its own
 * arrays unchanged, which is right only while the elements have not grown; the asserts stop
 * the build the day one does, so that whoever appends a field also gives ABI 1.0 plugins a
 * copy in the old layout. */
#define SS_PARAMDEF_SIZE_1_0 offsetof(ssParamDef, defaultDoc)
#define SS_DESCRIPTOR_SIZE_1_0 offsetof(ssPluginDescriptor, paramStride)
#define SS_PARAMDEF_SIZE_1_1 (offsetof(ssParamDef, defaultDoc) + sizeof(const char *))
_Static_assert(sizeof(ssBodyState) == 35 * sizeof(double), "ssBodyState grew: give ABI 1.0 plugins the 1.0 layout");
_Static_assert(sizeof(ssContact) == 4 * sizeof(int) + 7 * sizeof(double), "ssContact grew: give ABI 1.0 plugins the 1.0 layout");
_Static_assert(sizeof(ssConstraintRow) == 2 * sizeof(int) + 13 * sizeof(double),
               "ssConstraintRow grew: give ABI 1.0 plugins the 1.0 layout");
_Static_assert(sizeof(ssWrench) == 6 * sizeof(double) && sizeof(ssTable) == 2 * sizeof(int) + sizeof(void *),
               "ssWrench and ssTable are frozen (plugin.h): add a parallel array instead");

struct ssRegistry {
	/* References: the creator's and one per scenario loaded with the registry
	 * (ssRegistry_Retain); the memory goes with the last one (ssRegistry_Destroy). */
	atomic_int references;
	int count, capacity;
	/* one allocation per plugin, so an ssLoadedPlugin stays where it is when more load */
	ssLoadedPlugin **plugins;
	int folderCount, folderCap;
	char **folders;
	int defaultsAdded;
	int searchDefault;
	int scanned; /* all folders scanned (LoadAll) */
	int dupCount, dupCap;
	char **dupNames; /* plugin names offered by more than one file: never used */
	ssDiag refusals; /* every file refused so far, once each, with the reason */
	ssDiag notes;    /* about the search path itself (relative entries): given once */
	int notesGiven;
};

/* A copy of text (NULL when out of memory). malloc, not strdup, so that the allocation
 * failure tests (tests/abi/test_registry_oom.c) can make it fail. */
static char *copyText(const char *text)
{
	size_t n = strlen(text) + 1;
	char *c = malloc(n);
	if (c) memcpy(c, text, n);
	return c;
}

/* A refusal goes to the caller's diag and is remembered, so a later lookup of a missing
 * plugin can still say why a file on the path did not load. */
__attribute__((format(printf, 4, 5))) static void refuse(ssRegistry *reg, ssDiag *diag, const char *file,
                                                        const char *fmt, ...)
{
	char msg[2048];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	ssDiag_Add(diag, SS_DIAG_ERROR, file, 0, 0, NULL, "%s", msg);
	for (int i = 0; i < reg->refusals.count; ++i)
		if (reg->refusals.items[i].message && !strcmp(reg->refusals.items[i].message, msg) &&
		    reg->refusals.items[i].file && !strcmp(reg->refusals.items[i].file, file))
			return;
	ssDiag_Add(&reg->refusals, SS_DIAG_ERROR, file, 0, 0, NULL, "%s", msg);
}

static char defaultFolder[PATH_MAX];

const char *ssDefaultPluginFolder(void)
{
	if (defaultFolder[0]) return defaultFolder;
	char exe[PATH_MAX];
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (n <= 0) return NULL;
	exe[n] = 0;
	char *slash = strrchr(exe, '/');
	if (!slash) return NULL;
	*slash = 0; /* .../bin */
	slash = strrchr(exe, '/');
	if (slash) *slash = 0; /* prefix */
	if (strlen(exe) + strlen(SS_PLUGIN_SUBDIR) + 2 > sizeof defaultFolder) return NULL;
	memcpy(defaultFolder, exe, strlen(exe) + 1);
	strcat(defaultFolder, "/");
	strcat(defaultFolder, SS_PLUGIN_SUBDIR);
	return defaultFolder;
}

ssRegistry *ssCreateRegistry(int searchDefault)
{
	ssRegistry *r = calloc(1, sizeof *r);
	if (!r) return NULL;
	atomic_init(&r->references, 1);
	r->searchDefault = searchDefault;
	return r;
}

ssRegistry *ssRegistry_Retain(ssRegistry *reg)
{
	if (reg) atomic_fetch_add_explicit(&reg->references, 1, memory_order_relaxed);
	return reg;
}

void ssRegistry_Destroy(ssRegistry *reg)
{
	if (!reg) return;
	/* the last reference frees: acquire-release so every write of the other holders is
	 * seen before the memory goes */
	if (atomic_fetch_sub_explicit(&reg->references, 1, memory_order_acq_rel) != 1) return;
	for (int i = 0; i < reg->count; ++i) {
		ssLoadedPlugin *lp = reg->plugins[i];
		free(lp->file);
		ssPluginDescriptor *copy = (ssPluginDescriptor *)lp->desc;
		free((void *)copy->params);
		free((void *)copy->model);
		free((void *)copy->integrator);
		free(copy);
		free(lp);
		/* Handles stay open until exit: instances or descriptors may still be referenced,
		 * and unloading code that registered atexit handlers is unsafe. */
	}
	free(reg->plugins);
	for (int i = 0; i < reg->folderCount; ++i) free(reg->folders[i]);
	free(reg->folders);
	for (int i = 0; i < reg->dupCount; ++i) free(reg->dupNames[i]);
	free(reg->dupNames);
	ssDiag_Free(&reg->refusals);
	ssDiag_Free(&reg->notes);
	free(reg);
}

/* 0, or -1 when out of memory (the folder is not added) */
static int addFolderAt(ssRegistry *reg, const char *folder, int front)
{
	char real[PATH_MAX];
	const char *f = realpath(folder, real) ? real : folder;
	for (int i = 0; i < reg->folderCount; ++i)
		if (strcmp(reg->folders[i], f) == 0) return 0;
	char *copy = copyText(f);
	if (!copy || SS_GROW(reg->folders, reg->folderCap, reg->folderCount + 1L, 8) != 0) {
		free(copy);
		return -1;
	}
	if (front) {
		memmove(reg->folders + 1, reg->folders, (size_t)reg->folderCount * sizeof *reg->folders);
		reg->folders[0] = copy;
	} else {
		reg->folders[reg->folderCount] = copy;
	}
	reg->folderCount++;
	reg->scanned = 0;
	return 0;
}

/* Scenario folders first, then STAGESEP_PLUGIN_PATH, then the build/install folder. A
 * relative STAGESEP_PLUGIN_PATH entry is ignored with a warning: resolved against the
 * current directory, it would let whatever folder the user happens to stand in decide
 * which code runs. */
static void addDefaults(ssRegistry *reg)
{
	if (reg->defaultsAdded || !reg->searchDefault) return;
	reg->defaultsAdded = 1;
	const char *env = getenv("STAGESEP_PLUGIN_PATH");
	if (env && *env) {
		char *copy = copyText(env);
		if (!copy)
			ssDiag_Add(&reg->notes, SS_DIAG_ERROR, NULL, 0, 0, NULL,
			           "out of memory while reading STAGESEP_PLUGIN_PATH: its folders are not searched");
		for (char *save = NULL, *tok = copy ? strtok_r(copy, ":", &save) : NULL; tok; tok = strtok_r(NULL, ":", &save)) {
			if (tok[0] != '/') {
				ssDiag_Add(&reg->notes, SS_DIAG_WARNING, NULL, 0, 0, NULL,
				           "STAGESEP_PLUGIN_PATH entry '%s' is not an absolute folder: ignored "
				           "(relative entries would depend on the current directory)", tok);
				continue;
			}
			if (addFolderAt(reg, tok, 0) != 0)
				ssDiag_Add(&reg->notes, SS_DIAG_ERROR, NULL, 0, 0, NULL,
				           "out of memory: the plugin folder '%s' is not searched", tok);
		}
		free(copy);
	}
	const char *def = ssDefaultPluginFolder();
	if (def && addFolderAt(reg, def, 0) != 0)
		ssDiag_Add(&reg->notes, SS_DIAG_ERROR, NULL, 0, 0, NULL, "out of memory: the plugin folder '%s' is not searched",
		           def);
}

/* The search path's own warnings go to the first caller that looks something up. */
static void giveNotes(ssRegistry *reg, ssDiag *diag)
{
	addDefaults(reg);
	if (reg->notesGiven || !diag) return;
	reg->notesGiven = 1;
	for (int i = 0; i < reg->notes.count; ++i) {
		const ssDiagItem *it = &reg->notes.items[i];
		ssDiag_Add(diag, it->level, it->file, 0, 0, NULL, "%s", it->message);
	}
}

/* Code is loaded only from places other users cannot write, as ssh does for its keys: a
 * folder or plugin file writable by every user is refused (the sticky bit does not help a
 * plugin folder: anyone may still add a file under a name not yet taken). Group write is
 * allowed (user-private groups are common). Returns 0 when trusted, else writes why. */
static int untrusted(const char *path, int isFolder, char *why, size_t whySize)
{
	struct stat st;
	if (stat(path, &st) != 0) {
		snprintf(why, whySize, "cannot inspect: %s", strerror(errno));
		return -1;
	}
	if (st.st_mode & S_IWOTH) {
		snprintf(why, whySize,
		         "%s is writable by every user (mode %04o): refused, anyone could replace the code "
		         "it runs; fix with: chmod o-w '%s'",
		         isFolder ? "plugin folder" : "plugin file", (unsigned)(st.st_mode & 07777), path);
		return -1;
	}
	if (!isFolder) return 0;
	/* every folder above: anyone who can write one without the sticky bit can rename the
	 * plugin folder away and put another in its place (a sticky /tmp is fine here) */
	char up[PATH_MAX];
	if (!realpath(path, up)) return 0;
	for (char *slash = strrchr(up, '/'); slash; slash = strrchr(up, '/')) {
		if (slash == up) slash[1] = 0; else *slash = 0;
		struct stat ps;
		if (stat(up, &ps) == 0 && (ps.st_mode & S_IWOTH) && !(ps.st_mode & S_ISVTX)) {
			snprintf(why, whySize,
			         "plugin folder %s is inside %s, which every user can write (mode %04o, no sticky bit): "
			         "refused, anyone could put another folder in its place; fix with: chmod o-w '%s'",
			         path, up, (unsigned)(ps.st_mode & 07777), up);
			return -1;
		}
		if (slash == up) break;
	}
	return 0;
}

int ssRegistry_AddFolder(ssRegistry *reg, const char *folder) { return addFolderAt(reg, folder, 1); }

/* Element size of a descriptor's params: the rule of ssDescriptor_Param in plugin.h (no 1.0
 * descriptor has paramStride; 0 in a 1.1 one means 1.1's ssParamDef). */
static size_t paramStride(const ssPluginDescriptor *d)
{
	if (!SS_DESCRIPTOR_HAS(d, paramStride)) return SS_PARAMDEF_SIZE_1_0;
	return d->paramStride ? d->paramStride : SS_PARAMDEF_SIZE_1_1;
}

int ssValidateDescriptor(const ssPluginDescriptor *d, char *why, size_t whySize)
{
	if (d->structSize < SS_DESCRIPTOR_SIZE_1_0) {
		snprintf(why, whySize, "descriptor structSize %u is smaller than ABI 1's", d->structSize);
		return -1;
	}
	size_t stride = paramStride(d);
	if (stride < SS_PARAMDEF_SIZE_1_0 || stride % sizeof(void *) != 0) {
		snprintf(why, whySize, "descriptor paramStride %zu is not the size of an ssParamDef (at least %zu)", stride,
		         (size_t)SS_PARAMDEF_SIZE_1_0);
		return -1;
	}
	if (!d->name || !*d->name) {
		snprintf(why, whySize, "descriptor has no name");
		return -1;
	}
	for (const char *c = d->name; *c; ++c)
		if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) {
			snprintf(why, whySize, "plugin name '%s' must use only [a-z0-9_]", d->name);
			return -1;
		}
	if (!d->version) {
		snprintf(why, whySize, "plugin '%s' has no version", d->name);
		return -1;
	}
	if (d->paramCount < 0 || (d->paramCount > 0 && !d->params)) {
		snprintf(why, whySize, "plugin '%s' declares %d parameters but no table", d->name, d->paramCount);
		return -1;
	}
	switch (d->kind) {
	case SS_PLUGIN_MECHANISM:
	case SS_PLUGIN_FORCE: {
		const ssModelVTable *m = d->model;
		const char *missing = !m ? "model" : !m->create ? "model->create" : !m->destroy ? "model->destroy" : !m->evaluate ? "model->evaluate" : NULL;
		if (missing) {
			snprintf(why, whySize, "plugin '%s' is a %s but its required callback %s is NULL", d->name,
			         d->kind == SS_PLUGIN_MECHANISM ? "mechanism" : "force", missing);
			return -1;
		}
		break;
	}
	case SS_PLUGIN_INTEGRATOR: {
		const ssIntegratorVTable *v = d->integrator;
		const char *missing = !v ? "integrator" : !v->create ? "integrator->create" : !v->destroy ? "integrator->destroy"
		                      : !v->start ? "integrator->start" : !v->step ? "integrator->step"
		                      : !v->interpolate ? "integrator->interpolate" : !v->stats ? "integrator->stats" : NULL;
		if (missing) {
			snprintf(why, whySize, "plugin '%s' is an integrator but its required callback %s is NULL", d->name, missing);
			return -1;
		}
		break;
	}
	default:
		snprintf(why, whySize, "plugin '%s' has unknown kind %d", d->name, (int)d->kind);
		return -1;
	}
	for (int i = 0; i < d->paramCount; ++i) {
		const ssParamDef *p = ssDescriptor_Param(d, i);
		if (!p->name || !*p->name) {
			snprintf(why, whySize, "plugin '%s': parameter %d has no name", d->name, i);
			return -1;
		}
		for (int k = 0; k < i; ++k)
			if (strcmp(ssDescriptor_Param(d, k)->name, p->name) == 0) {
				snprintf(why, whySize, "plugin '%s': parameter '%s' is declared twice", d->name, p->name);
				return -1;
			}
		if (p->type < SS_PARAM_REAL || p->type > SS_PARAM_VECTOR3) {
			snprintf(why, whySize, "plugin '%s': parameter '%s' has unknown type %d", d->name, p->name, (int)p->type);
			return -1;
		}
		int numeric = p->type == SS_PARAM_REAL || p->type == SS_PARAM_INT || p->type == SS_PARAM_BOOL ||
		              p->type == SS_PARAM_VECTOR3;
		if (numeric && (isnan(p->minValue) || isnan(p->maxValue) || p->minValue > p->maxValue)) {
			snprintf(why, whySize, "plugin '%s': parameter '%s' has bounds [%g, %g] that are empty", d->name,
			         p->name, p->minValue, p->maxValue);
			return -1;
		}
		int minExclusive = (p->flags & SS_PARAM_MIN_EXCLUSIVE) != 0;
		if (numeric && !(p->flags & SS_PARAM_REQUIRED) &&
		    (p->defaultValue < p->minValue || p->defaultValue > p->maxValue || isnan(p->defaultValue) ||
		     (minExclusive && p->defaultValue == p->minValue))) {
			snprintf(why, whySize, "plugin '%s': parameter '%s' has default %g outside its own bounds %s%g, %g]",
			         d->name, p->name, p->defaultValue, minExclusive ? "(" : "[", p->minValue, p->maxValue);
			return -1;
		}
	}
	return 0;
}

/* The host's own copy of a descriptor in the layout of this ABI: fields, parameters and
 * callbacks the plugin's (older) structs do not cover read as zero/NULL, so the rest of the
 * core indexes d->params[i] and calls vtable fields without checking sizes again. The
 * plugin's own descriptor stays untouched. NULL when out of memory. */
static ssPluginDescriptor *normalisedCopy(const ssPluginDescriptor *pd)
{
	ssPluginDescriptor *d = calloc(1, sizeof *d);
	ssParamDef *params = calloc((size_t)(pd->paramCount > 0 ? pd->paramCount : 1), sizeof *params);
	if (!d || !params) {
		free(d);
		free(params);
		return NULL;
	}
	memcpy(d, pd, pd->structSize < sizeof *d ? pd->structSize : sizeof *d);
	size_t stride = paramStride(pd);
	for (int i = 0; i < pd->paramCount; ++i)
		memcpy(&params[i], ssDescriptor_Param(pd, i), stride < sizeof *params ? stride : sizeof *params);
	d->structSize = sizeof *d;
	d->paramStride = sizeof *params;
	d->params = params;
	d->model = NULL;
	d->integrator = NULL;
	if (pd->model && (pd->kind == SS_PLUGIN_MECHANISM || pd->kind == SS_PLUGIN_FORCE)) {
		ssModelVTable *m = calloc(1, sizeof *m);
		if (m) {
			memcpy(m, pd->model, pd->model->structSize < sizeof *m ? pd->model->structSize : sizeof *m);
			m->structSize = sizeof *m;
		}
		d->model = m;
	}
	if (pd->integrator && pd->kind == SS_PLUGIN_INTEGRATOR) {
		ssIntegratorVTable *v = calloc(1, sizeof *v);
		if (v) {
			memcpy(v, pd->integrator, pd->integrator->structSize < sizeof *v ? pd->integrator->structSize : sizeof *v);
			v->structSize = sizeof *v;
		}
		d->integrator = v;
	}
	if ((pd->model && !d->model) || (pd->integrator && !d->integrator)) {
		free((void *)d->model);
		free((void *)d->integrator);
		free(params);
		free(d);
		return NULL;
	}
	return d;
}

static const ssLoadedPlugin *findLoaded(const ssRegistry *reg, const char *name)
{
	for (int i = 0; i < reg->count; ++i)
		if (strcmp(reg->plugins[i]->desc->name, name) == 0) return reg->plugins[i];
	return NULL;
}

/* Loads one file; with expectName, its descriptor must carry that name (checked before the
 * plugin is registered, so a misnamed file never stands in for another plugin). */
static const ssLoadedPlugin *loadFile(ssRegistry *reg, const char *file, const char *expectName, ssDiag *diag)
{
	char real[PATH_MAX];
	if (!realpath(file, real)) {
		refuse(reg, diag, file, "cannot open plugin: %s", strerror(errno));
		return NULL;
	}
	for (int i = 0; i < reg->count; ++i)
		if (strcmp(reg->plugins[i]->file, real) == 0) return reg->plugins[i];
	char why[3 * PATH_MAX + 512], folder[PATH_MAX];
	snprintf(folder, sizeof folder, "%s", real);
	char *slash = strrchr(folder, '/');
	if (slash && slash != folder) *slash = 0;
	if (untrusted(folder, 1, why, sizeof why) != 0 || untrusted(real, 0, why, sizeof why) != 0) {
		refuse(reg, diag, real, "%s", why);
		return NULL;
	}

	dlerror();
	void *h = dlopen(real, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		const char *e = dlerror();
		refuse(reg, diag, real, "not a loadable shared object: %s", e ? e : "unknown dlopen error");
		return NULL;
	}
	/* The ABI version, from the data symbol, before any function of the plugin is called
	 * (a plugin of another major version may have another entry signature). A plugin
	 * without the symbol was built for ABI 1.0, whose entry is known. */
	dlerror();
	const ssPluginAbi *abi = dlsym(h, SS_ABI_SYMBOL);
	uint32_t abiMinor = 0;
	if (abi && !dlerror()) {
		if (abi->major != SS_ABI_VERSION) {
			refuse(reg, diag, real,
			       "ABI version mismatch: plugin was built for ABI %u.%u (its symbol %s), this stagesep has ABI "
			       "%u.%u; rebuild the plugin",
			       abi->major, abi->minor, SS_ABI_SYMBOL, SS_ABI_VERSION, SS_ABI_MINOR);
			dlclose(h);
			return NULL;
		}
		abiMinor = abi->minor;
	} else {
		abi = NULL;
	}
	dlerror();
	void *sym = dlsym(h, SS_ENTRY_SYMBOL);
	const char *e = dlerror();
	if (e || !sym) {
		refuse(reg, diag, real, "no entry symbol '%s': %s", SS_ENTRY_SYMBOL,
		           e ? e : "symbol is NULL");
		dlclose(h);
		return NULL;
	}
	ssPluginEntryFn entry;
	memcpy(&entry, &sym, sizeof entry); /* object pointer to function pointer (POSIX) */
	const ssPluginDescriptor *d = entry();
	if (!d) {
		refuse(reg, diag, real, "entry symbol '%s' returned NULL", SS_ENTRY_SYMBOL);
		dlclose(h);
		return NULL;
	}
	/* The ABI version is read before anything else in the descriptor. */
	if (d->abiVersion != SS_ABI_VERSION) {
		refuse(reg, diag, real,
		           "ABI version mismatch: plugin was built for ABI %u, this stagesep has ABI %u; rebuild the plugin",
		           d->abiVersion, SS_ABI_VERSION);
		dlclose(h);
		return NULL;
	}
	if (ssValidateDescriptor(d, why, sizeof why) != 0) {
		refuse(reg, diag, real, "bad descriptor: %s", why);
		dlclose(h);
		return NULL;
	}
	if (expectName && strcmp(d->name, expectName) != 0) {
		refuse(reg, diag, real,
		       "the file is named for plugin '%s' but its descriptor says '%s': a plugin's file must be "
		       "named <name>.so after the name in its descriptor",
		       expectName, d->name);
		dlclose(h);
		return NULL;
	}
	const ssLoadedPlugin *dup = findLoaded(reg, d->name);
	if (dup) {
		/* remembered so that Find refuses the name later; out of memory, the name is only
		 * refused here (the first file stays the one loaded) */
		char *name = copyText(d->name);
		if (name && SS_GROW(reg->dupNames, reg->dupCap, reg->dupCount + 1L, 4) == 0) {
			reg->dupNames[reg->dupCount++] = name;
		} else {
			free(name);
		}
		refuse(reg, diag, real, "duplicate plugin name '%s': already loaded from %s",
		           d->name, dup->file);
		dlclose(h);
		return NULL;
	}
	if (SS_GROW(reg->plugins, reg->capacity, reg->count + 1L, 16) != 0) {
		refuse(reg, diag, real, "out of memory while loading the plugin");
		dlclose(h);
		return NULL;
	}
	ssPluginDescriptor *copy = normalisedCopy(d);
	char *fileCopy = copyText(real);
	ssLoadedPlugin *lp = malloc(sizeof *lp);
	if (!copy || !fileCopy || !lp) {
		if (copy) {
			free((void *)copy->params);
			free((void *)copy->model);
			free((void *)copy->integrator);
		}
		free(copy);
		free(fileCopy);
		free(lp);
		refuse(reg, diag, real, "out of memory while loading the plugin");
		dlclose(h);
		return NULL;
	}
	reg->plugins[reg->count++] = lp;
	lp->desc = copy;
	lp->file = fileCopy;
	lp->handle = h;
	lp->abiMinor = abiMinor;
	return lp;
}

const ssLoadedPlugin *ssRegistry_LoadFile(ssRegistry *reg, const char *file, ssDiag *diag)
{
	return loadFile(reg, file, NULL, diag);
}

static int endsWithSo(const char *n)
{
	size_t l = strlen(n);
	return l > 3 && strcmp(n + l - 3, ".so") == 0;
}

static int cmpStr(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* Loads every *.so of one folder, in name order so results do not depend on readdir. */
static int scanFolder(ssRegistry *reg, const char *folder, ssDiag *diag)
{
	char why[3 * PATH_MAX + 512];
	if (access(folder, F_OK) == 0 && untrusted(folder, 1, why, sizeof why) != 0) {
		refuse(reg, diag, folder, "%s", why);
		return 0;
	}
	DIR *dir = opendir(folder);
	if (!dir) return 0;
	char **names = NULL;
	int n = 0, cap = 0, lost = 0;
	for (struct dirent *de; (de = readdir(dir));) {
		if (!endsWithSo(de->d_name)) continue;
		if (SS_GROW(names, cap, n + 1L, 16) != 0) {
			lost = 1;
			break;
		}
		char *name = copyText(de->d_name);
		if (!name) {
			lost = 1;
			break;
		}
		names[n++] = name;
	}
	closedir(dir);
	if (n) qsort(names, (size_t)n, sizeof *names, cmpStr);
	int loaded = 0;
	for (int i = 0; i < n; ++i) {
		size_t size = strlen(folder) + strlen(names[i]) + 2;
		char *path = malloc(size);
		if (path) {
			snprintf(path, size, "%s/%s", folder, names[i]);
			/* A file already loaded under the same path is fine; a second file with the
			 * same plugin name is refused with both paths named. */
			if (ssRegistry_LoadFile(reg, path, diag)) loaded++;
		} else {
			lost = 1;
		}
		free(path);
		free(names[i]);
	}
	free(names);
	if (lost)
		ssDiag_Add(diag, SS_DIAG_ERROR, folder, 0, 0, NULL,
		           "out of memory while listing the plugin folder: some of its plugins were not loaded");
	return loaded;
}

int ssRegistry_LoadAll(ssRegistry *reg, ssDiag *diag)
{
	giveNotes(reg, diag);
	int total = 0;
	for (int i = 0; i < reg->folderCount; ++i) total += scanFolder(reg, reg->folders[i], diag);
	reg->scanned = 1;
	return total;
}

/* A plugin name that can be a file name: never a path, never hidden. */
static int plainName(const char *name)
{
	if (!name || !*name || strlen(name) > 200) return 0;
	for (const char *c = name; *c; ++c)
		if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) return 0;
	return 1;
}

const ssLoadedPlugin *ssRegistry_Find(ssRegistry *reg, const char *name, ssDiag *diag)
{
	giveNotes(reg, diag);
	/* after a full scan (`plugins`, `schema`), a name offered by two files is refused */
	for (int i = 0; i < reg->dupCount; ++i)
		if (!strcmp(reg->dupNames[i], name)) {
			const ssLoadedPlugin *p = findLoaded(reg, name);
			char key[300];
			snprintf(key, sizeof key, "duplicate plugin name '%s'", name);
			for (int k = 0; k < reg->refusals.count; ++k) {
				const ssDiagItem *it = &reg->refusals.items[k];
				if (it->message && strstr(it->message, key)) ssDiag_Add(diag, SS_DIAG_ERROR, it->file, 0, 0, NULL, "%s", it->message);
			}
			ssDiag_Add(diag, SS_DIAG_ERROR, p ? p->file : NULL, 0, 0, NULL,
			           "plugin '%s' is offered by more than one file on the plugin path; remove one", name);
			return NULL;
		}
	const ssLoadedPlugin *p = findLoaded(reg, name);
	if (p || !plainName(name)) return p;
	/* Only <name>.so is opened, never the other files of a folder: opening a shared object
	 * runs its start-up code. Every folder is looked at, so that two files offering the
	 * same name are refused rather than whichever comes first being used. */
	char *found[2] = {NULL, NULL};
	int nFound = 0;
	for (int i = 0; i < reg->folderCount && nFound < 2; ++i) {
		char path[PATH_MAX], real[PATH_MAX];
		if (snprintf(path, sizeof path, "%s/%s.so", reg->folders[i], name) >= (int)sizeof path) continue;
		struct stat st;
		if (stat(path, &st) != 0 || !S_ISREG(st.st_mode) || !realpath(path, real)) continue;
		if (nFound == 1 && !strcmp(found[0], real)) continue;
		if (!(found[nFound] = copyText(real))) {
			ssDiag_Add(diag, SS_DIAG_ERROR, path, 0, 0, NULL, "out of memory while looking for plugin '%s'", name);
			free(found[0]);
			return NULL;
		}
		nFound++;
	}
	if (nFound == 2) {
		ssDiag_Add(diag, SS_DIAG_ERROR, found[1], 0, 0, NULL,
		           "plugin '%s' is offered by two files on the plugin path, %s and %s: refused rather than "
		           "guessing which one to run; remove or rename one (search order: plugin_paths, "
		           "STAGESEP_PLUGIN_PATH, the installed plugins)",
		           name, found[0], found[1]);
	} else if (nFound == 1) {
		p = loadFile(reg, found[0], name, diag);
	}
	free(found[0]);
	free(found[1]);
	return p;
}

int ssRegistry_FileNames(ssRegistry *reg, char ***names)
{
	addDefaults(reg);
	*names = NULL;
	int n = 0, cap = 0;
	for (int i = 0; i < reg->folderCount; ++i) {
		DIR *dir = opendir(reg->folders[i]);
		if (!dir) continue;
		for (struct dirent *de; (de = readdir(dir));) {
			if (!endsWithSo(de->d_name)) continue;
			size_t l = strlen(de->d_name) - 3;
			char *stem = strndup(de->d_name, l);
			if (!stem) continue;
			int skip = !plainName(stem);
			for (int k = 0; k < n && !skip; ++k) skip = !strcmp((*names)[k], stem);
			if (!skip && SS_GROW(*names, cap, n + 1L, 32) != 0) skip = 1;
			if (skip) {
				free(stem);
				continue;
			}
			(*names)[n++] = stem;
		}
		closedir(dir);
	}
	if (n) qsort(*names, (size_t)n, sizeof **names, cmpStr);
	return n;
}

int ssRegistry_Count(const ssRegistry *reg) { return reg->count; }
const ssLoadedPlugin *ssRegistry_At(const ssRegistry *reg, int i)
{
	return i >= 0 && i < reg->count ? reg->plugins[i] : NULL;
}
