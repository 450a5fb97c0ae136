/* PNG checks for the figure tests: signature, IHDR size, and a decode (zlib + PNG row
 * filters) that counts the pixels of the data colours. */
#ifndef SS_TEST_PNGCHECK_H
#define SS_TEST_PNGCHECK_H

typedef struct PngInfo {
	int valid;          /* signature and IHDR read */
	int width, height;
	int decoded;        /* pixels decoded (zlib present and the data consistent) */
	long bluish;        /* pixels whose blue exceeds red by more than 40 (data series) */
	long nonWhite;      /* pixels that are not white */
	char why[200];
} PngInfo;

/* Reads and checks path; fills info. Returns 0 when the file is a valid PNG. */
int pngCheck(const char *path, PngInfo *info);

#endif
