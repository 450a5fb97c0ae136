/* The campaign's progress bar, sent to the options' message log (only the process that writes
 * the results draws it). */
#include "mc/campaign.h"

#include <stdio.h>

void ssMcProgress_Draw(Campaign *c, int final)
{
	if (!c->progress) return;
	double now = ssMcCampaign_Now();
	if (!final && now - c->lastDraw < 0.2) return;
	c->lastDraw = now;
	long done = c->next;
	double frac = c->N > 0 ? (double)done / (double)c->N : 1.0;
	char bar[31];
	int fill = (int)(frac * 30.0);
	for (int i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '.';
	bar[30] = 0;
	char eta[32] = "--:--";
	if (c->rowsThisRun > 0 && done < c->N) {
		double rate = (double)c->rowsThisRun / (now - c->t0);
		long sec = (long)((double)(c->N - done) / rate + 0.5);
		snprintf(eta, sizeof eta, "%ld:%02ld:%02ld", sec / 3600, (sec / 60) % 60, sec % 60);
	} else if (done >= c->N) {
		snprintf(eta, sizeof eta, "done");
	}
	ssMessage_Send(&c->opt->log, final ? SS_MESSAGE_PROGRESS_END : SS_MESSAGE_PROGRESS,
	               "[%s] %ld/%ld runs, %ld failed, ETA %s", bar, done, c->N, c->failedSoFar, eta);
}
