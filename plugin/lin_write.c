/* A linear model to MATLAB .mat (libmatio, level 5) and JSON
 * (hd_linear_write_mat, hd_linear_write_json). */
#include <errno.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_linear.h>
#include <matio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A rows x cols row-major matrix as a MATLAB (column-major) double. */
static int put_matrix(mat_t *f, const char *name, const double *a, int rows, int cols) {
  double *cm = malloc(sizeof(double) * ((size_t)rows * cols + 1));
  if (!cm) return -1;
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < cols; j++) cm[(size_t)j * rows + i] = a[(size_t)i * cols + j];
  size_t dims[2] = {(size_t)rows, (size_t)cols};
  matvar_t *v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, cm, 0);
  int rc = v ? Mat_VarWrite(f, v, MAT_COMPRESSION_NONE) : -1;
  Mat_VarFree(v);
  free(cm);
  return rc;
}

/* n strings as an n x 1 cell array of char rows. */
static int put_names(mat_t *f, const char *name, const char (*s)[HD_NAME_MAX], int n, size_t stride) {
  size_t dims[2] = {(size_t)n, 1};
  matvar_t *cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
  if (!cell) return -1;
  for (int i = 0; i < n; i++) {
    const char *text = (const char *)s + stride * (size_t)i;
    size_t d[2] = {1, strlen(text)};
    matvar_t *c = Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UTF8, 2, d, (void *)text, 0);
    if (!c) {
      Mat_VarFree(cell);
      return -1;
    }
    Mat_VarSetCell(cell, i, c);
  }
  int rc = Mat_VarWrite(f, cell, MAT_COMPRESSION_NONE);
  Mat_VarFree(cell);
  return rc;
}

int hd_linear_write_mat(const hd_linear *l, const char *path, char *err, size_t errlen) {
  if (!l || !path) return HD_EINVAL;
  remove(path);
  mat_t *f = Mat_CreateVer(path, "hydrode linear model", MAT_FT_MAT5);
  if (!f) {
    if (err && errlen) snprintf(err, errlen, "cannot write '%s': %s", path, strerror(errno));
    return HD_EIO;
  }
  double t = l->t;
  int rc = put_matrix(f, "A", l->A, l->nx, l->nx) || put_matrix(f, "B", l->B, l->nx, l->nu) ||
           put_matrix(f, "C", l->C, l->ny, l->nx) || put_matrix(f, "D", l->D, l->ny, l->nu) ||
           put_matrix(f, "x_op", l->x_op, l->nx, 1) || put_matrix(f, "u_op", l->u_op, l->nu, 1) ||
           put_matrix(f, "y_op", l->y_op, l->ny, 1) || put_matrix(f, "xdot_op", l->xdot_op, l->nx, 1) ||
           put_matrix(f, "t", &t, 1, 1) ||
           put_names(f, "x_names", l->x_name, l->nx, HD_NAME_MAX) ||
           put_names(f, "u_names", l->u_name, l->nu, HD_NAME_MAX) ||
           put_names(f, "y_names", l->y_name, l->ny, HD_NAME_MAX) ||
           put_names(f, "x_units", (const char (*)[HD_NAME_MAX])(const void *)l->x_unit, l->nx, 16) ||
           put_names(f, "u_units", (const char (*)[HD_NAME_MAX])(const void *)l->u_unit, l->nu, 16) ||
           put_names(f, "y_units", (const char (*)[HD_NAME_MAX])(const void *)l->y_unit, l->ny, 16);
  Mat_Close(f);
  if (rc) {
    if (err && errlen) snprintf(err, errlen, "cannot write '%s' (libmatio failed)", path);
    return HD_EIO;
  }
  return HD_OK;
}

static void json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f);
    if ((unsigned char)*s >= 0x20) fputc(*s, f);
  }
  fputc('"', f);
}

static void json_names(FILE *f, const char *key, const char *s, int n, size_t stride) {
  fprintf(f, "  \"%s\": [", key);
  for (int i = 0; i < n; i++) {
    if (i) fputs(", ", f);
    json_str(f, s + stride * (size_t)i);
  }
  fputs("],\n", f);
}

static void json_matrix(FILE *f, const char *key, const double *a, int rows, int cols, int last) {
  fprintf(f, "  \"%s\": [", key);
  for (int i = 0; i < rows; i++) {
    fputs(i ? ",\n    [" : "\n    [", f);
    for (int j = 0; j < cols; j++) fprintf(f, "%s%.17g", j ? ", " : "", a[(size_t)i * cols + j]);
    fputc(']', f);
  }
  fprintf(f, "]%s\n", last ? "" : ",");
}

static void json_vector(FILE *f, const char *key, const double *a, int n) {
  fprintf(f, "  \"%s\": [", key);
  for (int i = 0; i < n; i++) fprintf(f, "%s%.17g", i ? ", " : "", a[i]);
  fputs("],\n", f);
}

int hd_linear_write_json(const hd_linear *l, const char *path, char *err, size_t errlen) {
  if (!l || !path) return HD_EINVAL;
  FILE *f = fopen(path, "w");
  if (!f) {
    if (err && errlen) snprintf(err, errlen, "cannot write '%s': %s", path, strerror(errno));
    return HD_EIO;
  }
  fprintf(f, "{\n  \"t\": %.17g,\n  \"closed_loop\": %d,\n  \"azimuths\": %d,\n  \"fd_error\": %.6g,\n", l->t,
          l->closed_loop, l->azimuths, l->fd_error);
  json_names(f, "x_names", (const char *)l->x_name, l->nx, HD_NAME_MAX);
  json_names(f, "x_units", (const char *)l->x_unit, l->nx, 16);
  json_names(f, "u_names", (const char *)l->u_name, l->nu, HD_NAME_MAX);
  json_names(f, "u_units", (const char *)l->u_unit, l->nu, 16);
  json_names(f, "y_names", (const char *)l->y_name, l->ny, HD_NAME_MAX);
  json_names(f, "y_units", (const char *)l->y_unit, l->ny, 16);
  json_vector(f, "x_op", l->x_op, l->nx);
  json_vector(f, "u_op", l->u_op, l->nu);
  json_vector(f, "y_op", l->y_op, l->ny);
  json_vector(f, "xdot_op", l->xdot_op, l->nx);
  json_matrix(f, "A", l->A, l->nx, l->nx, 0);
  json_matrix(f, "B", l->B, l->nx, l->nu, 0);
  json_matrix(f, "C", l->C, l->ny, l->nx, 0);
  json_matrix(f, "D", l->D, l->ny, l->nu, 1);
  fputs("}\n", f);
  int bad = ferror(f);
  int e = errno;
  if (fclose(f) != 0 || bad) {
    if (err && errlen) snprintf(err, errlen, "cannot write '%s': %s", path, strerror(e ? e : EIO));
    return HD_EIO;
  }
  return HD_OK;
}
