/*
 * Evaluates every array of one generated model header at the default parameters
 * and at changed tunable parameters, and prints them for tests/c_header.rs.
 *
 * Build: gcc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -I generated \
 *            -DWING_MODEL=triangular '-DWING_HEADER="triangular.h"' tests/c/check.c -lm
 *
 * Output lines (numbers with %.17g, which read back exactly):
 *   param SET K VALUE            tunable K of parameter set SET (0 = defaults, 1 = changed)
 *   array SET NAME LEN NROWS NCOLS
 *   colptr NAME J VALUE          CSC pattern (set 0 only)
 *   rowidx NAME K VALUE
 *   value SET NAME I VALUE
 */
#include <stdio.h>
#include <stdlib.h>

#include WING_HEADER

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define M(x) CAT(WING_MODEL, x)

typedef M(_params) params_t;

static int count_tunables(void)
{
    int n = 0;
    int k;
    for (k = 0; k < (int)(sizeof(M(_param_names)) / sizeof(M(_param_names)[0])); ++k) {
        if (M(_param_names)[k] != NULL) {
            n = k + 1;
        }
    }
    return n;
}

static int dump(int set, const params_t *p, double *buffer)
{
    const int n_arrays = (int)(sizeof(M(_arrays)) / sizeof(M(_arrays)[0]));
    double values[64];
    int a;
    int k;
    int n_tunables = count_tunables();
    if (n_tunables > 64) {
        return 1;
    }
    M(_params_to_array)(p, values);
    for (k = 0; k < n_tunables; ++k) {
        printf("param %d %d %.17g\n", set, k, values[k]);
    }
    for (a = 0; a < n_arrays; ++a) {
        const M(_array) *arr = &M(_arrays)[a];
        int i;
        printf("array %d %s %d %d %d\n", set, arr->name, arr->len, arr->nrows, arr->ncols);
        if (set == 0 && arr->col_ptr != NULL) {
            for (i = 0; i <= arr->ncols; ++i) {
                printf("colptr %s %d %d\n", arr->name, i, arr->col_ptr[i]);
            }
            for (i = 0; i < arr->len; ++i) {
                printf("rowidx %s %d %d\n", arr->name, i, arr->row_idx[i]);
            }
        }
        arr->values(p, buffer);
        for (i = 0; i < arr->len; ++i) {
            printf("value %d %s %d %.17g\n", set, arr->name, i, buffer[i]);
        }
    }
    return 0;
}

int main(void)
{
    const int n_arrays = (int)(sizeof(M(_arrays)) / sizeof(M(_arrays)[0]));
    params_t p = M(_params_default)();
    double values[64];
    double *buffer;
    int longest = 1;
    int a;
    int k;
    int status;
    for (a = 0; a < n_arrays; ++a) {
        if (M(_arrays)[a].len > longest) {
            longest = M(_arrays)[a].len;
        }
    }
    buffer = (double *)malloc(sizeof(double) * (size_t)longest);
    if (buffer == NULL) {
        return 2;
    }
    status = dump(0, &p, buffer);
    /* changed tunables: every one moved off its default */
    M(_params_to_array)(&p, values);
    for (k = 0; k < count_tunables(); ++k) {
        values[k] = values[k] * 1.5 + 0.01;
    }
    M(_params_from_array)(&p, values);
    status |= dump(1, &p, buffer);
    free(buffer);
    return status;
}
