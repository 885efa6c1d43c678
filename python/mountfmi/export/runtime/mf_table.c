/*
 * mf_table.c -- the base-motion table of models that declare one (MF_MODEL.table_file):
 * a CSV record (time, displacement) from the FMU's resources, interpolated by a natural
 * cubic spline, version-neutral.
 *
 * Read once at instantiation (errors: the instance is not created and the message names
 * the file and the line).  Before every model evaluation the runtime writes the spline's
 * s, s', s'' at the model's argument tau = table_arg(p, t) into the model's three hidden
 * inputs u[table_u..table_u+2], and (s', s'', s''') dtau/dt into their first input
 * derivatives, so the generated equations, their Jacobian and the output derivatives
 * J [xdot; udot] + dydt need nothing else.  Only + - * / and comparisons: the same bits
 * on every platform.
 */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_runtime.h"

#define LINE_MAX_LEN 4096
#define PATH_MAX_LEN 4096

/* Decodes a file URI (FMI 2 fmuResourceLocation: file:///C:/x, file:/x, file://localhost/x,
   the common misspelling file://C:/x, percent-encoded) or copies a native path (FMI 3 resourcePath), then appends name. */
static int resource_path(const char *where, int is_uri, const char *name, char *out, size_t n) {
    size_t k = 0, len;
    const char *s = where;
    if (is_uri) {
        if (strncmp(s, "file:", 5) != 0) return -1;
        s += 5;
        if (strncmp(s, "///", 3) == 0) s += 2;
        else if (strncmp(s, "//localhost/", 12) == 0) s += 11;
        else if (strncmp(s, "//", 2) == 0 && s[2] && (s[3] == ':' || s[3] == '|')) s += 1;
        else if (strncmp(s, "//", 2) == 0) return -1;   /* a remote host */
        /* file:///C:/dir -> C:/dir (a drive letter after the slash) */
        if (s[0] == '/' && ((s[1] >= 'A' && s[1] <= 'Z') || (s[1] >= 'a' && s[1] <= 'z')) &&
            (s[2] == ':' || s[2] == '|'))
            s++;
    }
    for (; *s; s++) {
        char c = *s;
        if (is_uri && c == '%') {
            int hi, lo;
            char h = s[1], l = h ? s[2] : 0;
            hi = h >= '0' && h <= '9' ? h - '0' : h >= 'a' && h <= 'f' ? h - 'a' + 10
               : h >= 'A' && h <= 'F' ? h - 'A' + 10 : -1;
            lo = l >= '0' && l <= '9' ? l - '0' : l >= 'a' && l <= 'f' ? l - 'a' + 10
               : l >= 'A' && l <= 'F' ? l - 'A' + 10 : -1;
            if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) return -1;
            c = (char)(hi * 16 + lo);
            s += 2;
        }
        if (k + 1 >= n) return -1;
        out[k++] = c;
    }
    if (k > 0 && out[k - 1] != '/' && out[k - 1] != '\\') {
        if (k + 1 >= n) return -1;
        out[k++] = '/';
    }
    len = strlen(name);
    if (k + len + 1 > n) return -1;
    memcpy(out + k, name, len + 1);
    return 0;
}

/* One number of a CSV field, '.' as decimal point whatever the importer's C locale. */
static int parse_number(const char *a, const char *b, double *v) {
    char buf[128], *end;
    const char *dp = localeconv()->decimal_point;
    size_t n = (size_t)(b - a), i;
    while (n > 0 && (*a == ' ' || *a == '\t')) { a++; n--; }
    while (n > 0 && (a[n - 1] == ' ' || a[n - 1] == '\t' || a[n - 1] == '\r')) n--;
    if (n == 0 || n >= sizeof buf) return -1;
    for (i = 0; i < n; i++) {
        char c = a[i];
        if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
              c == 'E'))
            return -1;   /* also refuses inf, nan, hex floats */
        buf[i] = (c == '.' && dp && dp[0]) ? dp[0] : c;
    }
    buf[n] = 0;
    *v = strtod(buf, &end);
    return *end == 0 ? 0 : -1;
}

/* 1: a data row (t, s), 0: blank or comment, -1: not two numbers. */
static int parse_row(const char *line, double *t, double *s) {
    const char *p = line, *sep;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == 0 || *p == '\n' || *p == '\r' || *p == '#') return 0;
    sep = strpbrk(p, ",;\t");
    if (!sep) return -1;
    if (parse_number(p, sep, t) != 0) return -1;
    p = sep + 1;
    sep = p + strcspn(p, "\n");
    if (strpbrk(p, ",;") && strpbrk(p, ",;") < sep) return -1;   /* a third column */
    return parse_number(p, sep, s) == 0 ? 1 : -1;
}

/* Natural cubic spline (s'' = 0 at both ends): second derivatives M by the Thomas
   algorithm on the tridiagonal system (diagonally dominant, no pivoting). */
static void spline(const double *t, const double *y, double *M, double *c, int n) {
    int i;
    M[0] = M[n - 1] = 0.0;
    c[0] = 0.0;
    for (i = 1; i < n - 1; i++) {
        double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        double r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        double d = 2.0 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / d;
        M[i] = (r - h0 * M[i - 1]) / d;
    }
    for (i = n - 2; i >= 1; i--) M[i] = M[i] - c[i] * M[i + 1];
}

/* The shortest of %.15g, %.16g, %.17g that reads back as x (for messages). */
static const char *short_g(double x, char *buf, size_t n) {
    int digits;
    for (digits = 15; digits < 17; digits++) {
        snprintf(buf, n, "%.*g", digits, x);
        if (strtod(buf, NULL) == x) return buf;
    }
    snprintf(buf, n, "%.17g", x);
    return buf;
}

/* Reads the rows (tt == NULL: only counts them).  Returns the row count, or -1 after
   reporting the error. */
static int read_rows(mf_instance *inst, const char *fn, FILE *f, const char *path,
                     double *tt, double *ss) {
    char line[LINE_MAX_LEN];
    int n = 0, lineno = 0, header_ok = 1;
    double t, s;
    while (fgets(line, sizeof line, f)) {
        int r;
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            mf_error(inst, "%s: %s line %d is longer than %d characters", fn, path, lineno,
                     LINE_MAX_LEN - 2);
            return -1;
        }
        /* a UTF-8 byte order mark (spreadsheet exports) is not part of the first line */
        r = parse_row(lineno == 1 && !strncmp(line, "\xEF\xBB\xBF", 3) ? line + 3 : line,
                      &t, &s);
        if (r == 0) continue;
        if (r < 0) {
            if (header_ok) { header_ok = 0; continue; }   /* one header line, first */
            line[strcspn(line, "\r\n")] = 0;
            mf_error(inst, "%s: %s line %d is not two numbers \"time, displacement\": \"%.60s\"",
                     fn, path, lineno, line);
            return -1;
        }
        header_ok = 0;
        if (!isfinite(t) || !isfinite(s)) {
            mf_error(inst, "%s: %s line %d has a value that is not finite", fn, path, lineno);
            return -1;
        }
        if (tt) {
            if (n > 0 && !(t > tt[n - 1])) {
                char a[32], b[32];
                mf_error(inst, "%s: %s line %d: time %s is not after the previous time %s "
                         "(times must increase strictly)", fn, path, lineno,
                         short_g(t, a, sizeof a), short_g(tt[n - 1], b, sizeof b));
                return -1;
            }
            tt[n] = t;
            ss[n] = s;
        }
        n++;
    }
    if (ferror(f)) {
        mf_error(inst, "%s: error reading %s", fn, path);
        return -1;
    }
    return n;
}

mf_status mf_table_load(mf_instance *inst, const char *fn, const char *where, int is_uri) {
    const mf_model *m = inst->model;
    char path[PATH_MAX_LEN];
    FILE *f;
    int n, n2;
    double *tab;
    if (!m->table_file) return MF_OK;
    if (!where || !where[0])
        return mf_error(inst, "%s: no resource location given: this FMU reads its table from "
                        "resources/%s", fn, m->table_file);
    if (resource_path(where, is_uri, m->table_file, path, sizeof path) != 0)
        return mf_error(inst, "%s: cannot make a local file name of the resource location "
                        "\"%s\"%s", fn, where, is_uri ? " (expected a file: URI)" : "");
    f = fopen(path, "rb");
    if (!f) return mf_error(inst, "%s: cannot open the table file %s", fn, path);
    n = read_rows(inst, fn, f, path, NULL, NULL);
    if (n < 0) { fclose(f); return MF_ERROR; }
    if (n < 4) {
        fclose(f);
        return mf_error(inst, "%s: %s has %d data rows; the table needs at least 4", fn, path, n);
    }
    tab = (double *)inst->alloc((size_t)4 * (size_t)n, sizeof(double));
    if (!tab) { fclose(f); return mf_error(inst, "%s: out of memory for %d table rows", fn, n); }
    rewind(f);
    n2 = read_rows(inst, fn, f, path, tab, tab + n);
    fclose(f);
    if (n2 != n) {
        inst->dealloc(tab);
        if (n2 >= 0) return mf_error(inst, "%s: %s changed while it was read", fn, path);
        return MF_ERROR;
    }
    spline(tab, tab + n, tab + 2 * n, tab + 3 * n, n);
    if (inst->table) inst->dealloc(inst->table);
    inst->table = tab;
    inst->ntable = n;
    return MF_OK;
}

/* s, s', s'', s''' of the spline at x; outside the table the natural spline continues
   along its end tangents (s'' = 0 there, so s stays C2). */
static void table_eval(const mf_instance *inst, double x, double d[4]) {
    const int n = inst->ntable;
    const double *t = inst->table, *y = t + n, *M = t + 2 * n;
    int lo = 0, hi = n - 1;
    double h, A, B;
    if (x < t[0] || x > t[n - 1]) {
        int e = x < t[0] ? 0 : n - 1;
        double slope;
        h = x < t[0] ? t[1] - t[0] : t[n - 1] - t[n - 2];
        slope = x < t[0] ? (y[1] - y[0]) / h - h * (2.0 * M[0] + M[1]) / 6.0
                         : (y[n - 1] - y[n - 2]) / h + h * (M[n - 2] + 2.0 * M[n - 1]) / 6.0;
        d[0] = y[e] + slope * (x - t[e]);
        d[1] = slope;
        d[2] = 0.0;
        d[3] = 0.0;
        return;
    }
    while (hi - lo > 1) {   /* t[lo] <= x <= t[hi] */
        int mid = lo + (hi - lo) / 2;
        if (x < t[mid]) hi = mid; else lo = mid;
    }
    h = t[hi] - t[lo];
    A = (t[hi] - x) / h;
    B = (x - t[lo]) / h;
    d[0] = A * y[lo] + B * y[hi] + ((A * A * A - A) * M[lo] + (B * B * B - B) * M[hi]) * (h * h) / 6.0;
    d[1] = (y[hi] - y[lo]) / h + (-(3.0 * A * A - 1.0) * M[lo] + (3.0 * B * B - 1.0) * M[hi]) * h / 6.0;
    d[2] = A * M[lo] + B * M[hi];
    d[3] = (M[hi] - M[lo]) / h;
}

int mf_table_fill(const mf_instance *inst, double t, double *u, double *du1) {
    const mf_model *m = inst->model;
    double arg[2], d[4];
    int k;
    if (!m->table_file) return 0;
    if (!inst->table || m->table_arg(inst->p, t, arg) != 0 || !isfinite(arg[0]) ||
        !isfinite(arg[1]))
        return -1;
    table_eval(inst, arg[0], d);
    for (k = 0; k < 3; k++) {
        u[m->table_u + k] = d[k];
        if (du1) du1[m->table_u + k] = d[k + 1] * arg[1];
    }
    return 0;
}
