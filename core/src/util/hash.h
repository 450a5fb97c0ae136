/*
 * The one hash of the core (64-bit FNV-1a) and the stream identities built on it: a
 * Monte Carlo draw's random stream is named by these identities (docs/montecarlo.md), so
 * they must never change for a given scenario text, and they are computed only here.
 */
#ifndef SS_HASH_H
#define SS_HASH_H

#include <stddef.h>
#include <stdint.h>

/** The FNV-1a offset basis: the hash of no bytes, where a hash starts. */
#define SS_FNV1A64_BASIS 0xcbf29ce484222325ull

/** FNV-1a (64 bits) of n bytes, continuing from h (SS_FNV1A64_BASIS for a new hash). */
uint64_t ssHash_Fnv1a64(uint64_t h, const void *bytes, size_t n);

/** A dispersed parameter's stream identity: the hash of its record path without a trailing
 *  "[k]" copy index ("mechanisms.bolts.impulse[2]" -> "mechanisms.bolts.impulse"), so the
 *  copies of one parameter share it (they are told apart by their copy number). */
uint64_t ssStreamId_Parameter(const char *recordPath);

/** A correlation group's stream identity: the hash of "group:" followed by the name, which
 *  keeps it apart from a parameter path of the same text. */
uint64_t ssStreamId_Group(const char *group);

#endif
