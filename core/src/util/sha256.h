/* SHA-256 (FIPS 180-4), for the scenario hash recorded in results. */
#ifndef SS_SHA256_H
#define SS_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct ssSha256 {
	uint32_t h[8];
	uint64_t bytes;
	uint8_t block[64];
	size_t fill;
} ssSha256;

void ssSha256_Init(ssSha256 *c);
void ssSha256_Update(ssSha256 *c, const void *data, size_t n);
void ssSha256_Final(ssSha256 *c, uint8_t digest[32]);
/** Digest of data as 64 lowercase hex digits + NUL. */
void ssSha256_Hex(const void *data, size_t n, char hex[65]);

#endif
