/*
 * Evaluates every array of one generated model header at the default parameters
 * and at changed tunable parameters, and prints them for tests/c_header.rs.
 *
 * Build: gcc -std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion -O2 -I generated \
 *            -DWING_MODEL=triangular '-DWING_HEADER="triangular.h"' -DWING_HASH=TRIANGULAR_MODEL_HASH tests/c/check.c -lm
 *
 * Output lines (numbers with %.17g, which read back exactly):
 *   hash VALUE                   the header's model hash macro (-DWING_HASH=<PREFIX>_MODEL_HASH)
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
typedef M(_real) real_t; /* float or double, as the header was emitted */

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

static int dump(int set, const params_t *p, real_t *buffer)
{
    const int n_arrays = (int)(sizeof(M(_arrays)) / sizeof(M(_arrays)[0]));
    real_t values[64];
    int a;
    int k;
    int n_tunables = count_tunables();
    if (n_tunables > 64) {
        return 1;
    }
    M(_params_to_array)(p, values);
    for (k = 0; k < n_tunables; ++k) {
        printf("param %d %d %.17g\n", set, k, (double)values[k]);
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
            printf("value %d %s %d %.17g\n", set, arr->name, i, (double)buffer[i]);
        }
    }
    return 0;
}

int main(void)
{
    const int n_arrays = (int)(sizeof(M(_arrays)) / sizeof(M(_arrays)[0]));
    params_t p = M(_params_default)();
    real_t values[64];
    real_t *buffer;
    int longest = 1;
    int a;
    int k;
    int status;
    printf("hash %llu\n", (unsigned long long)WING_HASH);
    for (a = 0; a < n_arrays; ++a) {
        if (M(_arrays)[a].len > longest) {
            longest = M(_arrays)[a].len;
        }
    }
    buffer = (real_t *)malloc(sizeof(real_t) * (size_t)longest);
    if (buffer == NULL) {
        return 2;
    }
    status = dump(0, &p, buffer);
    /* changed tunables: every one moved off its default */
    M(_params_to_array)(&p, values);
    for (k = 0; k < count_tunables(); ++k) {
        values[k] = values[k] * (real_t)1.5 + (real_t)0.01;
    }
    M(_params_from_array)(&p, values);
    status |= dump(1, &p, buffer);
    free(buffer);
    return status;
}
