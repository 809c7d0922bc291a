/*
 * Console and start-up for a Cortex-M4F image under ARM semihosting (QEMU's
 * `-semihosting`, or a debug probe): the vector table, a reset handler that copies
 * .data, clears .bss and enables the FPU before any floating-point code, and the two
 * semihosting calls the example uses. No C library start-up files and no stdio, so
 * nothing here can reach malloc.
 */
#include <stdint.h>

#include "board.h"

/* Provided by the linker script (mps2_an386.ld). */
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

int main(void);
void Reset_Handler(void);
void Default_Handler(void);

/* Semihosting operation numbers (ARM's semihosting specification). */
#define SYS_WRITE0 0x04
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

/* Coprocessor Access Control Register; CP10 and CP11 (the FPU) full access. */
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define CPACR_FPU_FULL_ACCESS (0xFu << 20)

static int semihost_call(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void board_write(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

/* Ends the run with `status` as the emulator's exit status. */
static void board_exit(int status)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)status;
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}

/* The Cortex-M vector table: the initial stack pointer, then the handlers (a struct, so
   that ISO C needs no cast between data and function pointers). */
typedef struct {
    uint32_t *initial_stack;
    void (*handlers[15])(void);
} vector_table_t;

__attribute__((section(".isr_vector"), used)) const vector_table_t vector_table = {
    &_estack,
    {
        Reset_Handler,
        Default_Handler, /* NMI */
        Default_Handler, /* HardFault */
        Default_Handler, /* MemManage */
        Default_Handler, /* BusFault */
        Default_Handler, /* UsageFault */
        0, 0, 0, 0,
        Default_Handler, /* SVCall */
        Default_Handler, /* DebugMonitor */
        0,
        Default_Handler, /* PendSV */
        Default_Handler, /* SysTick */
    },
};

/* Any fault ends the run with status 3, so a test sees it instead of a hang. */
void Default_Handler(void)
{
    board_write("fault\n");
    board_exit(3);
}

void Reset_Handler(void)
{
    uint32_t *src = &_sidata;
    uint32_t *dst = &_sdata;
    while (dst < &_edata) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    SCB_CPACR |= CPACR_FPU_FULL_ACCESS;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    board_exit(main());
}
