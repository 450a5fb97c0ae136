# The public interface (include/stagesep/stagesep.h) as a program embedding stagesep uses it:
# built without the core's private headers.
ss_add_test(api_embed SOURCES test_embed.c PUBLIC_ONLY TIMEOUT 120)
