#include "util/message.h"

#include <stdarg.h>
#include <stdio.h>

static ssMessageLog defaultLog;

void ssMessage_Send(const ssMessageLog *log, ssMessageKind kind, const char *format, ...)
{
	if (!log || !log->fn) return;
	char text[1024];
	va_list ap;
	va_start(ap, format);
	vsnprintf(text, sizeof text, format, ap);
	va_end(ap);
	log->fn(log->context, kind, text);
}

void ssMessage_EndProgress(const ssMessageLog *log)
{
	if (log && log->fn) log->fn(log->context, SS_MESSAGE_PROGRESS_END, NULL);
}

void ssMessage_SetDefaultLog(ssMessageFn fn, void *context)
{
	defaultLog.fn = fn;
	defaultLog.context = context;
}

ssMessageLog ssMessage_DefaultLog(void) { return defaultLog; }
