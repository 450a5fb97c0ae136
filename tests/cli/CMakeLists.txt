# The command-line tool: help and version, exit statuses, Monte Carlo replay of one run.
ss_add_test(cli_tool SOURCES test_cli.c TIMEOUT 300)
ss_add_test(cli_mutations SOURCES test_mutations.c TIMEOUT 900)
