/*
 * Plugin loader and registry. Plugins are found in, in this order: folders a scenario names
 * (plugin_paths), STAGESEP_PLUGIN_PATH (':'-separated absolute folders; a relative entry is
 * ignored with a warning), and the plugin folder of the build or install
 * (../lib/stagesep/plugins next to the executable). Never the current directory.
 * A scenario's plugin NAME is looked up as the file NAME.so in every folder, and only that
 * file is opened (opening a shared object runs its start-up code); its descriptor must say
 * NAME. Two folders offering NAME.so is a refusal. A folder or file writable by every user
 * is refused. Only `plugins` and `schema` scan whole folders (ssRegistry_LoadAll).
 * Every refusal names the file and the reason.
 *
 * Lifetime. A registry is reference counted: ssCreateRegistry gives the caller one
 * reference, every scenario loaded with it takes one more (ssLoadScenario*), and
 * ssRegistry_Destroy gives one back; the memory goes with the last. Every ssLoadedPlugin the
 * registry hands out (ssRegistry_Find, _LoadFile, _At), with its desc (the host's copy of
 * the descriptor, parameters and vtables) and file, stays at the same address and valid
 * until then: loading more plugins never moves one. So a scenario's plugin uses stay valid
 * however the caller orders ssRegistry_Destroy and ssScenario_Destroy; a pointer kept by
 * anything else must not outlive the holder's own reference (take one with
 * ssRegistry_Retain). The shared objects themselves stay open until the process ends.
 * References may be taken and given back from any thread; everything else of a registry is
 * for one thread at a time.
 */
#ifndef SS_REGISTRY_H
#define SS_REGISTRY_H

#include "stagesep/plugin.h"
#include "util/diag.h"

/** A loaded plugin; owned by the registry, valid while any reference to it is held. */
typedef struct ssLoadedPlugin {
	/** The host's copy of the plugin's descriptor in this ABI's layout (fields, parameters
	 *  and callbacks an older plugin does not have are zero/NULL; abiMinor and paramStride
	 *  are the host's), so d->params[i] indexes right whatever the plugin was built with. */
	const ssPluginDescriptor *desc;
	char *file;   /**< absolute path of the shared object */
	void *handle; /**< dlopen handle */
	uint32_t abiMinor; /**< ABI minor version the plugin was built for (0: no data symbol) */
} ssLoadedPlugin;

typedef struct ssRegistry ssRegistry;

/** Creates an empty registry holding one reference (the caller's); searchDefault != 0 adds
 *  the default folders to the path. NULL when out of memory. */
ssRegistry *ssCreateRegistry(int searchDefault);
/** Takes one more reference (reg may be NULL); returns reg. */
ssRegistry *ssRegistry_Retain(ssRegistry *reg);
/** Gives one reference back; the last one frees the registry and its ssLoadedPlugin
 *  records (NULL: nothing). */
void ssRegistry_Destroy(ssRegistry *reg);

/** Adds a folder to search (before the defaults). Duplicate folders are ignored. Returns 0,
 *  or -1 when out of memory (the folder is not added). */
int ssRegistry_AddFolder(ssRegistry *reg, const char *folder);

/** Loads one shared object; on refusal writes the reason to diag and returns NULL. */
const ssLoadedPlugin *ssRegistry_LoadFile(ssRegistry *reg, const char *file, ssDiag *diag);

/** Scans every folder on the path for *.so files and loads them all (runs each one's
 *  start-up code: for listings only); refusals go to diag. */
int ssRegistry_LoadAll(ssRegistry *reg, ssDiag *diag);

/** Finds a plugin by name: an already loaded one, else the file NAME.so on the path (only
 *  that file is opened). NULL when none; refusals (two files, wrong descriptor name, bad
 *  file, untrusted folder) are errors in diag, a missing file adds nothing. */
const ssLoadedPlugin *ssRegistry_Find(ssRegistry *reg, const char *name, ssDiag *diag);

/** The plugin names the path offers by file name (stems of *.so, sorted, unique), without
 *  opening any file: for "did you mean" suggestions. Returns the count; the caller frees
 *  each name and the array. */
int ssRegistry_FileNames(ssRegistry *reg, char ***names);

int ssRegistry_Count(const ssRegistry *reg);
/** Plugin i in load order (0 <= i < ssRegistry_Count), NULL outside. */
const ssLoadedPlugin *ssRegistry_At(const ssRegistry *reg, int i);

/** Checks a descriptor; returns 0 or writes why not into why. */
int ssValidateDescriptor(const ssPluginDescriptor *d, char *why, size_t whySize);

/** Plugin folder of the build or install, derived from the executable's location. */
const char *ssDefaultPluginFolder(void);

#endif
