#include "csv.h"

/* |x| * 10^decimals must stay below this to be written exactly as an integer. */
#define CSV_LIMIT 9.0e15

size_t csv_text(char *out, size_t cap, const char *s)
{
    size_t n = 0;
    while (n < cap && out[n] != '\0') {
        ++n;
    }
    while (*s != '\0') {
        if (n + 1 >= cap) {
            return cap;
        }
        out[n++] = *s++;
    }
    out[n] = '\0';
    return n;
}

size_t csv_fixed(char *out, size_t cap, double x, int decimals)
{
    char digits[32];
    int count = 0;
    int d;
    double scaled = x < 0.0 ? -x : x;
    unsigned long long whole;
    if (decimals < 0 || decimals > CSV_MAX_DECIMALS) {
        decimals = CSV_MAX_DECIMALS;
    }
    for (d = 0; d < decimals; ++d) {
        scaled *= 10.0;
    }
    /* NaN fails every comparison, so it lands here too */
    if (!(scaled < CSV_LIMIT)) {
        return csv_text(out, cap, "nan");
    }
    whole = (unsigned long long)(scaled + 0.5);
    /* the digits, least significant first; at least one before the point */
    while (count < (int)sizeof digits - 1 && (whole > 0 || count <= decimals)) {
        digits[count++] = (char)('0' + (int)(whole % 10u));
        whole /= 10u;
    }
    {
        char text[40];
        int n = 0;
        int i;
        if (x < 0.0 && scaled + 0.5 >= 1.0) {
            text[n++] = '-';
        }
        for (i = count - 1; i >= 0; --i) {
            text[n++] = digits[i];
            if (i == decimals && decimals > 0) {
                text[n++] = '.';
            }
        }
        text[n] = '\0';
        return csv_text(out, cap, text);
    }
}
