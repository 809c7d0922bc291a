/*
 * The little a controller example needs from its platform: write a line of text and
 * stop with an exit status. `host.c` implements it with stdio for a desktop build;
 * `semihost.c` with ARM semihosting for a Cortex-M image run under a debugger or QEMU
 * (no C library I/O, so the image links no heap).
 */
#ifndef BOARD_H
#define BOARD_H

/* Writes the NUL-terminated text `s` to the console. */
void board_write(const char *s);

#endif
