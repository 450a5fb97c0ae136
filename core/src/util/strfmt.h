/*
 * snprintf for labels and messages that may be cut: the text is truncated silently to the
 * buffer (always terminated). For text whose loss would change a result, check snprintf's
 * return instead.
 */
#ifndef SS_STRFMT_H
#define SS_STRFMT_H

#include <stddef.h>

void ssStr_Format(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif
