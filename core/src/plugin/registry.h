/*
 * Plugin loader and registry. Plugins are found in, in this order: folders a scenario names
 * (plugin_paths), STAGESEP_PLUGIN_PATH (':'-separated), and the plugin folder of the build
 * or install (../lib/stagesep/plugins next to the executable). Never the current directory.
 * Every refusal names the file and the reason.
 */
#ifndef SS_REGISTRY_H
#define SS_REGISTRY_H

#include "stagesep/plugin.h"
#include "util/diag.h"

typedef struct ssLoadedPlugin {
	const ssPluginDescriptor *desc;
	char *file;   /**< absolute path of the shared object */
	void *handle; /**< dlopen handle */
} ssLoadedPlugin;

typedef struct ssRegistry ssRegistry;

/** Creates an empty registry; searchDefault != 0 adds the default folders to the path. */
ssRegistry *ssCreateRegistry(int searchDefault);
void ssRegistry_Destroy(ssRegistry *reg);

/** Adds a folder to search (before the defaults). Duplicate folders are ignored. */
void ssRegistry_AddFolder(ssRegistry *reg, const char *folder);

/** Loads one shared object; on refusal writes the reason to diag and returns NULL. */
const ssLoadedPlugin *ssRegistry_LoadFile(ssRegistry *reg, const char *file, ssDiag *diag);

/** Scans every folder on the path for *.so files and loads them; refusals go to diag. */
int ssRegistry_LoadAll(ssRegistry *reg, ssDiag *diag);

/** Finds a plugin by name, loading from the path if needed. NULL when none. */
const ssLoadedPlugin *ssRegistry_Find(ssRegistry *reg, const char *name, ssDiag *diag);

int ssRegistry_Count(const ssRegistry *reg);
const ssLoadedPlugin *ssRegistry_At(const ssRegistry *reg, int i);

/** Checks a descriptor; returns 0 or writes why not into why. */
int ssValidateDescriptor(const ssPluginDescriptor *d, char *why, size_t whySize);

/** Plugin folder of the build or install, derived from the executable's location. */
const char *ssDefaultPluginFolder(void);

#endif
