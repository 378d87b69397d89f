/* hydrode CLI — whole files: read one, replace one so that a reader never
 * sees it half written, make a folder with its parents. */
#ifndef HYDRODE_APP_FILEIO_H
#define HYDRODE_APP_FILEIO_H

#include <stddef.h>
#include <stdio.h>

/* A file's whole text (NUL-terminated; *len its length when len is not
 * NULL), or NULL with errno set. Caller frees. */
char *app_read_file(const char *path, size_t *len);

/* Write path through PATH.PID.tmp and a rename: fill(f, user) writes the
 * content. Processes writing the same file at once each use their own
 * temporary file, and the last rename wins whole. 0, or -1 with errno set
 * (the temporary file removed). */
int app_replace_file(const char *path, void (*fill)(FILE *f, const void *user), const void *user);

/* mkdir -p. 0, or -1 with errno set. */
int app_mkdirs(const char *dir);

#endif
