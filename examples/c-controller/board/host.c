/* Console for a desktop build: standard output. */
#include <stdio.h>

#include "board.h"

void board_write(const char *s)
{
    fputs(s, stdout);
}
