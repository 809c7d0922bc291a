/*
 * Fixed-point text for the example's CSV, without printf: the C library's float
 * formatting (newlib's dtoa) allocates from the heap, which a controller image must not
 * link. The same code formats the host and the Cortex-M output, so the two can be
 * compared line by line.
 */
#ifndef CSV_H
#define CSV_H

#include <stddef.h>

/* Largest number of decimals `csv_fixed` writes. */
#define CSV_MAX_DECIMALS 9

/*
 * Appends `x` with `decimals` digits after the point (rounded to nearest) to the
 * NUL-terminated text in `out` (capacity `cap` bytes, NUL included); a non-finite or too
 * large value is written as `nan`. Returns the new length, or `cap` when it did not fit.
 */
size_t csv_fixed(char *out, size_t cap, double x, int decimals);

/* Appends the NUL-terminated `s` to `out` as `csv_fixed` does. */
size_t csv_text(char *out, size_t cap, const char *s);

#endif
