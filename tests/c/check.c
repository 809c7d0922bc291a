/*
 * Evaluates every array of one generated model header at the default parameters
 * and at changed tunable parameters, and prints them for tests/c_header.rs.
 *
 * Build: gcc -std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion -O2 -I generated \
 *            -DWING_MODEL=triangular '-DWING_HEADER="triangular.h"' -DWING_HASH=TRIANGULAR_MODEL_HASH tests/c/check.c -lm
 *
 * A header in the data-file layout (docs/generated-code.md#data-files) is built with
 * -DWING_DATA=1 '-DWING_DATA_LEN=<PREFIX>_DATA_FILE_LEN', and the program takes the data
 * file's path as its argument. The sizes come as -DWING_N_MASSES=<PREFIX>_N_MASSES and
 * likewise WING_N_JOINTS, WING_N_STENCIL, WING_N_INPUTS.
 *
 * Output lines (numbers with %.17g, which read back exactly):
 *   hash VALUE                   the header's model hash macro (-DWING_HASH=<PREFIX>_MODEL_HASH)
 *   mass I ...                   every field of point mass I (then joint, stencil, actuator)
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

#if defined(WING_DATA)
/* the checked data file: the constants of every table and array */
static M(_data) data;
#define MASS(i) M(_mass_at)(&data, (i))
#define JOINT(i) M(_joint_at)(&data, (i))
#define STENCIL_MASS(k) M(_joint_stencil_mass_at)(&data, (k))
#define STENCIL_COEFF(k) M(_joint_stencil_coeff_at)(&data, (k))
#define ACTUATOR(j) M(_actuator_at)(&data, (j))
#define COL_PTR(arr, j) M(_data_index)(&data, (size_t)(arr)->col_ptr_at + (size_t)(j))
#define ROW_IDX(arr, k) M(_data_index)(&data, (size_t)(arr)->row_idx_at + (size_t)(k))
#define HAS_PATTERN(arr) ((arr)->col_ptr_at >= 0)
#define VALUES(arr, p, out) (arr)->values(&data, (p), (out))
#else
#define MASS(i) M(_masses)[i]
#define JOINT(i) M(_joints)[i]
#define STENCIL_MASS(k) M(_joint_stencil_mass)[k]
#define STENCIL_COEFF(k) M(_joint_stencil_coeff)[k]
#define ACTUATOR(j) M(_actuators)[j]
#define COL_PTR(arr, j) (arr)->col_ptr[j]
#define ROW_IDX(arr, k) (arr)->row_idx[k]
#define HAS_PATTERN(arr) ((arr)->col_ptr != NULL)
#define VALUES(arr, p, out) (arr)->values((p), (out))
#endif

/* The geometry tables, the same lines whichever layout the header has. */
static void dump_geometry(void)
{
    int i;
    for (i = 0; i < WING_N_MASSES; ++i) {
        M(_mass) m = MASS(i);
        printf("mass %d %d %d %d %.17g %.17g %.17g %.17g %.17g %.17g %d %d %d %d\n", i, m.wing, m.row, m.span_index,
               (double)m.position[0], (double)m.position[1], (double)m.position[2], (double)m.root_point[0],
               (double)m.root_point[1], (double)m.root_point[2], m.span_in, m.span_out, m.chord_prev, m.chord_next);
    }
    for (i = 0; i < WING_N_JOINTS; ++i) {
        M(_joint) j = JOINT(i);
        printf("joint %d %d %d %d %d %d %d\n", i, j.kind, j.wing, j.mass, j.stencil_start, j.stencil_len, j.actuated);
    }
    for (i = 0; i < WING_N_STENCIL; ++i) {
        printf("stencil %d %d %.17g\n", i, STENCIL_MASS(i), (double)STENCIL_COEFF(i));
    }
    for (i = 0; i < WING_N_INPUTS; ++i) {
        printf("actuator %d %d\n", i, ACTUATOR(i));
    }
}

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
        if (set == 0 && HAS_PATTERN(arr)) {
            for (i = 0; i <= arr->ncols; ++i) {
                printf("colptr %s %d %d\n", arr->name, i, COL_PTR(arr, i));
            }
            for (i = 0; i < arr->len; ++i) {
                printf("rowidx %s %d %d\n", arr->name, i, ROW_IDX(arr, i));
            }
        }
        VALUES(arr, p, buffer);
        for (i = 0; i < arr->len; ++i) {
            printf("value %d %s %d %.17g\n", set, arr->name, i, (double)buffer[i]);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const int n_arrays = (int)(sizeof(M(_arrays)) / sizeof(M(_arrays)[0]));
    params_t p = M(_params_default)();
    real_t values[64];
    real_t *buffer;
    int longest = 1;
    int a;
    int k;
    int status;
#if defined(WING_DATA)
    unsigned char *bytes;
    int loaded;
    if (argc != 2) {
        fprintf(stderr, "usage: %s DATA_FILE\n", argv[0]);
        return 2;
    }
    bytes = (unsigned char *)malloc((size_t)WING_DATA_LEN);
    if (bytes == NULL) {
        return 2;
    }
    loaded = M(_data_read_file)(&data, argv[1], bytes, (size_t)WING_DATA_LEN);
    if (loaded != 0) {
        fprintf(stderr, "the data file was refused: %d\n", loaded);
        free(bytes);
        return 3;
    }
#else
    (void)argc;
    (void)argv;
#endif
    printf("hash %llu\n", (unsigned long long)WING_HASH);
    dump_geometry();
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
    /* changed tunables: every one moved off its default (unless dump refused their count:
       values[] holds no more) */
    if (count_tunables() <= 64) {
        M(_params_to_array)(&p, values);
        for (k = 0; k < count_tunables(); ++k) {
            values[k] = values[k] * (real_t)1.5 + (real_t)0.01;
        }
        M(_params_from_array)(&p, values);
        status |= dump(1, &p, buffer);
    }
    free(buffer);
#if defined(WING_DATA)
    free(bytes);
#endif
    return status;
}
