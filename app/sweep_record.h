/* hydrode CLI — the result of one sweep case (DIR/cases/ID/result.json):
 * written by the case's process, read back by whoever builds the summary
 * (the local runner, MPI rank 0 from the message that carries the text,
 * --collect from the file), so every way of running a sweep summarises the
 * same bytes. JSON with 17-digit numbers: values read back bit for bit. */
#ifndef HYDRODE_APP_SWEEP_RECORD_H
#define HYDRODE_APP_SWEEP_RECORD_H

#include <stddef.h>

#include "app/stats.h"
#include "app/sweep.h"

typedef struct app_channel_result {
  char name[HD_NAME_MAX];               /* as the sim spells it */
  char unit[HD_NAME_MAX];               /* output unit, "" for none */
  app_stats_result st;
  int ndel;                             /* DELs, one per Wohler exponent */
  double wohler[APP_SWEEP_MAX_WOHLER];  /* - */
  double del[APP_SWEEP_MAX_WOHLER];     /* unit of the channel */
} app_channel_result;

typedef struct app_case_result {
  int id;
  char hash[17];           /* the case's hash, 16 hex digits */
  int ok;                  /* 1: ran to the end; 0: failed (message says why) */
  char message[1536];
  double window;           /* s, simulated time the statistics span */
  double neq;              /* equivalent cycles of the DELs */
  int nchannel;
  app_channel_result *channel; /* owned */
} app_case_result;

/* Write r as JSON to path (app_replace_file: a reader never sees half a
 * record). 0, or -1 with errno set. */
int app_record_write(const char *path, const app_case_result *r);

/* Parse a record's text; `name` names it in messages. 0, or -1 with a
 * message. r->channel is allocated: free with app_record_free. */
int app_record_parse(const char *text, size_t len, const char *name, app_case_result *r, char *err,
                     size_t errlen);

/* Free what a parse allocated (not r itself). */
void app_record_free(app_case_result *r);

/* A record text's failure message into msg ("" when the case finished). */
void app_record_message(const char *text, char *msg, size_t cap);

#endif
