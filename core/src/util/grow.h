/*
 * The core's growing array: one function for the "double the capacity when full" that every
 * list of the parser, the diagnostics and the reports needs, with the overflow check and the
 * out-of-memory rule written once: on failure nothing changes (the array and its capacity
 * stay valid, the caller reports the failure).
 */
#ifndef SS_GROW_H
#define SS_GROW_H

#include <stddef.h>

/** Makes room for at least need elements of elemSize bytes in the array *itemsPtr (a T **,
 *  passed as void * so any element type fits) of capacity *cap: the capacity doubles from
 *  first (>= 1) until need fits. Returns 0, or -1 when memory runs out or the size would
 *  overflow (then *itemsPtr and *cap are unchanged). */
int ssGrow(void *itemsPtr, int *cap, long need, size_t elemSize, int first);

/** ssGrow for an array variable and its int capacity: SS_GROW(d->items, d->capacity, n + 1, 8). */
#define SS_GROW(items, cap, need, first) ssGrow(&(items), &(cap), (need), sizeof *(items), (first))

/** ssGrow with a size_t capacity, for byte buffers that may pass INT_MAX elements (message
 *  buffers of the worker pool and the MPI ranks). Same rules; first >= 1. */
int ssGrowSize(void *itemsPtr, size_t *cap, size_t need, size_t elemSize, size_t first);

/** ssGrowSize for an array variable and its size_t capacity. */
#define SS_GROW_SIZE(items, cap, need, first) ssGrowSize(&(items), &(cap), (need), sizeof *(items), (first))

#endif
