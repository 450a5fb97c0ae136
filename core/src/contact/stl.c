/*
 * STL reader (ASCII and binary) for mesh geometry parts (issue 4).
 */
#include "contact/contact.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "util/fsutil.h"

static float readF32(const unsigned char *p)
{
	uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
	float f;
	memcpy(&f, &u, sizeof f);
	return f;
}

static int parseAscii(const char *text, double **tris, char *err, size_t errSize)
{
	size_t cap = 64, nv = 0;
	double *v = malloc(cap * 3 * sizeof(double));
	if (!v) {
		snprintf(err, errSize, "out of memory");
		return -1;
	}
	const char *p = text;
	while ((p = strstr(p, "vertex")) != NULL) {
		/* "vertex" as a keyword, not inside another word */
		if (p > text && !(p[-1] == ' ' || p[-1] == '\t' || p[-1] == '\n' || p[-1] == '\r')) {
			p += 6;
			continue;
		}
		p += 6;
		if (nv == cap) {
			cap *= 2;
			double *nvp = realloc(v, cap * 3 * sizeof(double));
			if (!nvp) {
				free(v);
				snprintf(err, errSize, "out of memory");
				return -1;
			}
			v = nvp;
		}
		for (int k = 0; k < 3; ++k) {
			char *end;
			errno = 0;
			double x = strtod(p, &end);
			if (end == p || errno) {
				free(v);
				snprintf(err, errSize, "ASCII STL: bad number after vertex %zu", nv + 1);
				return -1;
			}
			v[3 * nv + k] = x;
			p = end;
		}
		++nv;
	}
	if (nv == 0 || nv % 3 != 0) {
		free(v);
		snprintf(err, errSize, "ASCII STL: %zu vertices, not a positive multiple of 3", nv);
		return -1;
	}
	*tris = v;
	return (int)(nv / 3);
}

int ssContact_LoadStl(const char *path, double **tris, char *err, size_t errSize)
{
	size_t size = 0;
	char *buf = ssReadFile(path, &size);
	*tris = NULL;
	if (!buf) {
		snprintf(err, errSize, "cannot read STL file '%s': %s", path, strerror(errno));
		return -1;
	}
	int n = -1;
	const unsigned char *u = (const unsigned char *)buf;
	uint32_t count = 0;
	if (size >= 84)
		count = (uint32_t)u[80] | ((uint32_t)u[81] << 8) | ((uint32_t)u[82] << 16) | ((uint32_t)u[83] << 24);
	if (size >= 84 && (uint64_t)84 + (uint64_t)50 * count == size) {
		if (count == 0) {
			snprintf(err, errSize, "binary STL '%s' has no triangles", path);
		} else {
			double *t = malloc((size_t)count * 9 * sizeof(double));
			if (!t) {
				snprintf(err, errSize, "out of memory");
			} else {
				for (uint32_t i = 0; i < count; ++i) {
					const unsigned char *rec = u + 84 + 50 * (size_t)i + 12; /* skip the normal */
					for (int k = 0; k < 9; ++k)
						t[9 * (size_t)i + k] = readF32(rec + 4 * k);
				}
				*tris = t;
				n = (int)count;
			}
		}
	} else if (size >= 5 && strncasecmp(buf, "solid", 5) == 0) {
		char e2[200];
		n = parseAscii(buf, tris, e2, sizeof e2);
		if (n < 0)
			snprintf(err, errSize, "'%s': %s", path, e2);
	} else {
		snprintf(err, errSize, "'%s' is neither ASCII STL (starts with 'solid') nor binary STL "
		         "(size 84 + 50 n)", path);
	}
	free(buf);
	if (n > 0) {
		for (size_t i = 0; i < (size_t)n * 9; ++i)
			if (!((*tris)[i] == (*tris)[i]) || (*tris)[i] > 1e300 || (*tris)[i] < -1e300) {
				free(*tris);
				*tris = NULL;
				snprintf(err, errSize, "'%s': non-finite coordinate", path);
				return -1;
			}
	}
	return n;
}
