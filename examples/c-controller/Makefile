# The controller example: a generated model header plus a gait table.
CC ?= gcc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -Werror -O2

controller: main.c gait_table.h ../../generated/triangular.h
	$(CC) $(CFLAGS) -I../../generated main.c -o $@ -lm

run: controller
	./controller 5

clean:
	rm -f controller

.PHONY: run clean
