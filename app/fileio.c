/* Whole files (see fileio.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/fileio.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

char *app_read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  long n = -1;
  if (fseek(f, 0, SEEK_END) == 0) n = ftell(f);
  char *buf = n >= 0 && fseek(f, 0, SEEK_SET) == 0 ? malloc((size_t)n + 1) : NULL;
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
    errno = EIO;
  }
  fclose(f);
  if (!buf) return NULL;
  buf[n] = '\0';
  if (len) *len = (size_t)n;
  return buf;
}

int app_replace_file(const char *path, void (*fill)(FILE *f, const void *user), const void *user) {
  size_t n = strlen(path) + 32;
  char *tmp = malloc(n);
  if (!tmp) return -1;
  snprintf(tmp, n, "%s.%ld.tmp", path, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) {
    free(tmp);
    return -1;
  }
  fill(f, user);
  int bad = ferror(f);
  int rc = (fclose(f) != 0 || bad) ? -1 : rename(tmp, path);
  if (rc) {
    int e = errno ? errno : EIO;
    remove(tmp);
    errno = e;
  }
  free(tmp);
  return rc;
}

/* Parents first, by recursion on the path without its last component. */
int app_mkdirs(const char *dir) {
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return 0;
    errno = ENOTDIR;
    return -1;
  }
  char *parent = strdup(dir);
  if (!parent) return -1;
  char *slash = strrchr(parent, '/');
  while (slash && slash > parent && slash[1] == '\0') { /* trailing slashes */
    *slash = '\0';
    slash = strrchr(parent, '/');
  }
  int rc = 0;
  if (slash && slash > parent) {
    *slash = '\0';
    rc = app_mkdirs(parent);
  }
  free(parent);
  if (rc) return -1;
  return mkdir(dir, 0777) == 0 || errno == EEXIST ? 0 : -1;
}
