# The C controller examples.
#
#   make run          the gait-table replay (replay.c) against generated/triangular.h
#   make loop         the closed loop (closed_loop.c) on the host, double and float
#   make arm          the closed loop as a Cortex-M4F image (arm-none-eabi-gcc, newlib)
#   make qemu         runs that image under qemu-system-arm (board mps2-an386)
#   make check        qemu's CSV against the host float build's, to 1e-4 relative
#   make size         arm-none-eabi-size of the image, and no malloc/free in it
#
# The closed loop's headers are made by wingc into build/<real>/; set WINGC to a built
# binary (e.g. WINGC=../../target/release/wingc) to skip cargo.

WINGC ?= cargo run --release -q --manifest-path ../../Cargo.toml --
MODEL := triangular
# reduced coordinates of the plant, and the schedule's speed grid and frequency
MODES ?= 24
SPEEDS ?= 0.1..0.5
GRID ?= 8
OMEGA ?= 4

CC ?= gcc
WARNINGS := -std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wconversion
CFLAGS ?= $(WARNINGS) -O2
ARM_CC ?= arm-none-eabi-gcc
ARM_CPU := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_CFLAGS := $(WARNINGS) -O2 $(ARM_CPU) -ffunction-sections -fdata-sections
ARM_LDFLAGS := $(ARM_CPU) -nostartfiles --specs=nosys.specs -T board/mps2_an386.ld -Wl,--gc-sections
QEMU ?= qemu-system-arm
# semihosting's console goes to a file (QEMU writes it to stderr otherwise, mixed with its own)
QEMU_FLAGS := -M mps2-an386 -display none -monitor none -serial null

LOOP_SOURCES := closed_loop.c csv.c
BUILD := build

# The headers depend on the settings they are made with and on the wingc that makes them
# (its path and the binary's time, or the checkout's commit when wingc comes from cargo):
# the stamp changes when one of those does, so changed settings remake the headers.
WINGC_ID := $(shell b=$$(command -v $(firstword $(WINGC)) 2>/dev/null) && ls -l --time-style=+%s "$$b" 2>/dev/null | cut -d' ' -f6-) $(shell git rev-parse HEAD 2>/dev/null)
SETTINGS := $(MODEL) $(MODES) $(SPEEDS) $(GRID) $(OMEGA) $(WINGC) $(WINGC_ID)
$(BUILD)/settings.stamp: FORCE
	@mkdir -p $(@D)
	@echo '$(SETTINGS)' | cmp -s - $@ || echo '$(SETTINGS)' > $@
FORCE:

.PHONY: run loop arm qemu check size headers clean FORCE

controller: replay.c gait_table.h ../../generated/$(MODEL).h
	$(CC) $(WARNINGS) -O2 -I../../generated replay.c -o $@ -lm

run: controller
	./controller 5

# the headers of one precision: the reduced plant and the speed schedule
$(BUILD)/%/$(MODEL)_plant.h: $(BUILD)/settings.stamp
	mkdir -p $(@D)
	$(WINGC) compile $(MODEL) --modes $(MODES) --real $* --c $@

$(BUILD)/%/$(MODEL)_schedule.h: $(BUILD)/settings.stamp
	mkdir -p $(@D)
	$(WINGC) gait schedule $(MODEL) --speeds $(SPEEDS) --n $(GRID) --omega $(OMEGA) --modes $(MODES) --real $* --out $(@D)/schedule --quiet
	cp $(@D)/schedule/$(MODEL)_schedule.h $@

headers: $(BUILD)/double/$(MODEL)_plant.h $(BUILD)/double/$(MODEL)_schedule.h \
         $(BUILD)/float/$(MODEL)_plant.h $(BUILD)/float/$(MODEL)_schedule.h

$(BUILD)/%/closed_loop: $(LOOP_SOURCES) board/host.c $(BUILD)/%/$(MODEL)_plant.h $(BUILD)/%/$(MODEL)_schedule.h
	$(CC) $(CFLAGS) -I. -Iboard -I$(@D) $(LOOP_SOURCES) board/host.c -o $@ -lm

$(BUILD)/arm/closed_loop.elf: $(LOOP_SOURCES) board/semihost.c board/mps2_an386.ld $(BUILD)/float/$(MODEL)_plant.h $(BUILD)/float/$(MODEL)_schedule.h
	mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) -I. -Iboard -I$(BUILD)/float $(LOOP_SOURCES) board/semihost.c $(ARM_LDFLAGS) -lm -o $@

loop: $(BUILD)/double/closed_loop $(BUILD)/float/closed_loop
	$(BUILD)/double/closed_loop > $(BUILD)/double.csv
	$(BUILD)/float/closed_loop > $(BUILD)/float.csv
	tail -n 1 $(BUILD)/double.csv $(BUILD)/float.csv

arm: $(BUILD)/arm/closed_loop.elf

qemu: $(BUILD)/arm/closed_loop.elf
	rm -f $(BUILD)/qemu.csv
	timeout 300 $(QEMU) $(QEMU_FLAGS) -chardev file,id=console,path=$(BUILD)/qemu.csv \
	  -semihosting-config enable=on,target=native,chardev=console -kernel $<
	head -n 3 $(BUILD)/qemu.csv
	tail -n 1 $(BUILD)/qemu.csv

size: $(BUILD)/arm/closed_loop.elf
	arm-none-eabi-size $<
	@if arm-none-eabi-nm $< | grep -E ' (_?malloc|_?calloc|_?realloc|_?free|_malloc_r|_free_r)$$'; then \
	  echo "error: the image links a heap allocator" >&2; exit 1; fi
	@echo "no malloc, calloc, realloc or free in the image"

check: loop qemu
	awk -F, -v tol=1e-4 'NR == FNR { v[FNR] = $$3; next } \
	  FNR > 1 { d = $$3 - v[FNR]; if (d < 0) d = -d; m = v[FNR] < 0 ? -v[FNR] : v[FNR]; \
	  if (d > tol * (m > 1e-3 ? m : 1e-3)) { print "line " FNR ": host float " v[FNR] ", qemu " $$3; bad = 1 } } \
	  END { if (FNR < 2) bad = 1; exit bad }' $(BUILD)/float.csv $(BUILD)/qemu.csv
	@echo "qemu's CSV equals the host float build's to 1e-4"

clean:
	rm -rf controller $(BUILD)
