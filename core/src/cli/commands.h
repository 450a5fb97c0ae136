/* The subcommands of the stagesep tool; one file each under cli/. Each returns the exit
 * status: 0 success, 1 requirements not met, 2 bad input, 3 internal or plugin failure. */
#ifndef SS_COMMANDS_H
#define SS_COMMANDS_H

enum { SS_EXIT_OK = 0, SS_EXIT_REQUIREMENT = 1, SS_EXIT_INPUT = 2, SS_EXIT_INTERNAL = 3 };

int ssCmd_Run(int argc, char **argv);
int ssCmd_Validate(int argc, char **argv);
int ssCmd_Plugins(int argc, char **argv);
int ssCmd_Schema(int argc, char **argv);
int ssCmd_Mc(int argc, char **argv);
int ssCmd_Compare(int argc, char **argv);
int ssCmd_Plot(int argc, char **argv);
int ssCmd_Sensitivity(int argc, char **argv);
int ssCmd_Rare(int argc, char **argv);
int ssCmd_Worstcase(int argc, char **argv);
int ssCmd_Sweep(int argc, char **argv);
int ssCmd_Screen(int argc, char **argv);
/** mc --sampling sobol (cli/cmd_sobol.c) */
int ssCmd_McSobol(int argc, char **argv);

#endif
