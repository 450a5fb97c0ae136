/*
 * The library's messages that are not errors: warnings and notes of a campaign ("run 7 does
 * not replay its runs.csv row identically") and its progress line. The library never prints:
 * it hands each message to the message log of its options, and the tool (cli/) prints them
 * where and how it likes. Errors are not messages: they go to ssDiag with the return code.
 */
#ifndef SS_MESSAGE_H
#define SS_MESSAGE_H

typedef enum ssMessageKind {
	SS_MESSAGE_NOTE = 0,         /**< a line of information ("retrying 2 failed runs: ...") */
	SS_MESSAGE_WARNING = 1,      /**< a line the tool shows as a warning */
	SS_MESSAGE_PROGRESS = 2,     /**< the progress line's new state, drawn over the last one */
	SS_MESSAGE_PROGRESS_END = 3  /**< the progress line's last state, after which the line
	                                  ends; text NULL: only end the line */
} ssMessageKind;

/** Receives one message: text is the message alone (no tool name, no newline, no "warning:"). */
typedef void (*ssMessageFn)(void *context, ssMessageKind kind, const char *text);

/** Where the messages of one call go; fn NULL: they are dropped. */
typedef struct ssMessageLog {
	ssMessageFn fn;
	void *context;
} ssMessageLog;

/** Formats the message and hands it to log->fn (nothing when log or log->fn is NULL). A
 *  message longer than 1023 bytes is cut there. */
void ssMessage_Send(const ssMessageLog *log, ssMessageKind kind, const char *format, ...)
	__attribute__((format(printf, 3, 4)));
/** Ends the progress line without a new state (SS_MESSAGE_PROGRESS_END, text NULL). */
void ssMessage_EndProgress(const ssMessageLog *log);

/** Sets, for this process, the log that the option defaults (ssMc_DefaultOptions) hand out
 *  (fn NULL: none, the default): the tool sets its printer once, as it does for runs'
 *  plugin messages (ssSetDefaultRunLog). */
void ssMessage_SetDefaultLog(ssMessageFn fn, void *context);
ssMessageLog ssMessage_DefaultLog(void);

#endif
