#include "pngcheck.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SS_HAVE_ZLIB
#include <zlib.h>
#endif

static uint32_t be32(const unsigned char *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

#ifdef SS_HAVE_ZLIB
static int paeth(int a, int b, int c)
{
	int p = a + b - c;
	int pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
	if (pa <= pb && pa <= pc) return a;
	if (pb <= pc) return b;
	return c;
}

static void decode(const unsigned char *idat, size_t idatLen, int colorType, PngInfo *info)
{
	int bpp = colorType == 2 ? 3 : colorType == 6 ? 4 : 0;
	if (!bpp) {
		snprintf(info->why, sizeof info->why, "colour type %d not decoded", colorType);
		return;
	}
	size_t stride = (size_t)info->width * (size_t)bpp;
	uLongf rawLen = (uLongf)((stride + 1) * (size_t)info->height);
	unsigned char *raw = malloc(rawLen);
	unsigned char *prev = calloc(stride, 1), *cur = malloc(stride);
	if (!raw || !prev || !cur || uncompress(raw, &rawLen, idat, (uLong)idatLen) != Z_OK ||
	    rawLen != (uLongf)((stride + 1) * (size_t)info->height)) {
		snprintf(info->why, sizeof info->why, "IDAT does not inflate to the image size");
		free(raw);
		free(prev);
		free(cur);
		return;
	}
	for (int y = 0; y < info->height; ++y) {
		const unsigned char *row = raw + (size_t)y * (stride + 1);
		int f = row[0];
		for (size_t x = 0; x < stride; ++x) {
			int a = x >= (size_t)bpp ? cur[x - (size_t)bpp] : 0, b = prev[x],
			    c = x >= (size_t)bpp ? prev[x - (size_t)bpp] : 0;
			int v = row[1 + x];
			switch (f) {
			case 1: v += a; break;
			case 2: v += b; break;
			case 3: v += (a + b) / 2; break;
			case 4: v += paeth(a, b, c); break;
			default: break;
			}
			cur[x] = (unsigned char)v;
		}
		for (int x = 0; x < info->width; ++x) {
			const unsigned char *p = cur + (size_t)x * (size_t)bpp;
			int r = p[0], g = p[1], bl = p[2];
			(void)g;
			if (bl > r + 40) info->bluish++;
			if (r < 250 || p[1] < 250 || bl < 250) info->nonWhite++;
		}
		memcpy(prev, cur, stride);
	}
	info->decoded = 1;
	free(raw);
	free(prev);
	free(cur);
}
#endif

int pngCheck(const char *path, PngInfo *info)
{
	memset(info, 0, sizeof *info);
	FILE *fp = fopen(path, "rb");
	if (!fp) {
		snprintf(info->why, sizeof info->why, "cannot open");
		return -1;
	}
	fseek(fp, 0, SEEK_END);
	long size = ftell(fp);
	fseek(fp, 0, SEEK_SET);
	unsigned char *buf = size > 0 ? malloc((size_t)size) : NULL;
	if (!buf || fread(buf, 1, (size_t)size, fp) != (size_t)size) {
		fclose(fp);
		free(buf);
		snprintf(info->why, sizeof info->why, "cannot read");
		return -1;
	}
	fclose(fp);
	static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
	if (size < 33 || memcmp(buf, sig, 8) != 0 || memcmp(buf + 12, "IHDR", 4) != 0 || be32(buf + 8) != 13) {
		snprintf(info->why, sizeof info->why, "no PNG signature and IHDR");
		free(buf);
		return -1;
	}
	info->width = (int)be32(buf + 16);
	info->height = (int)be32(buf + 20);
	int depth = buf[24], colorType = buf[25], interlace = buf[28];
	info->valid = 1;
	/* gather the IDAT chunks */
	size_t off = 8, idatLen = 0;
	unsigned char *idat = malloc((size_t)size);
	int sawEnd = 0;
	while (idat && off + 12 <= (size_t)size) {
		uint32_t len = be32(buf + off);
		const unsigned char *type = buf + off + 4;
		if (off + 12 + len > (size_t)size) break;
		if (!memcmp(type, "IDAT", 4)) {
			memcpy(idat + idatLen, buf + off + 8, len);
			idatLen += len;
		}
		if (!memcmp(type, "IEND", 4)) {
			sawEnd = 1;
			break;
		}
		off += 12 + len;
	}
	if (!sawEnd || idatLen == 0) {
		snprintf(info->why, sizeof info->why, "truncated: no IEND or no IDAT");
		info->valid = 0;
	}
#ifdef SS_HAVE_ZLIB
	if (info->valid && depth == 8 && interlace == 0) decode(idat, idatLen, colorType, info);
	else if (info->valid) snprintf(info->why, sizeof info->why, "depth %d / interlace %d not decoded", depth, interlace);
#else
	(void)depth;
	(void)colorType;
	(void)interlace;
	snprintf(info->why, sizeof info->why, "built without zlib: pixels not decoded");
#endif
	free(idat);
	free(buf);
	return info->valid ? 0 : -1;
}
