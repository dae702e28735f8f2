/* Minimal Cortex-M4F start-up for QEMU mps2-an386: vector table, FPU enable, hand over to newlib's
 * crt0 (_start: stack/heap from semihosting, .bss clear, constructors, main, exit -> semihosting). */
#include <stdint.h>

extern void _start(void);
extern uint32_t __stack_top;

void Reset_Handler(void);
void Fault_Handler(void);

void Reset_Handler(void)
{
	/* CPACR: full access to CP10/CP11 (the FPU) before any float instruction */
	volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
	*cpacr |= (0xFu << 20);
	__asm volatile("dsb\n\tisb");
	_start();
	for (;;) {
	}
}

void Fault_Handler(void)
{
	/* semihosting SYS_EXIT with ADP_Stopped_RunTimeError so QEMU exits non-zero */
	register uint32_t r0 __asm("r0") = 0x18u;
	register uint32_t r1 __asm("r1") = 0x20023u;
	__asm volatile("bkpt 0xAB" : : "r"(r0), "r"(r1) : "memory");
	for (;;) {
	}
}

/* Entries as integers: ISO C has no conversion between function and object pointers. */
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
	(uintptr_t)&__stack_top,
	(uintptr_t)Reset_Handler,
	(uintptr_t)Fault_Handler, /* NMI */
	(uintptr_t)Fault_Handler, /* HardFault */
	(uintptr_t)Fault_Handler, /* MemManage */
	(uintptr_t)Fault_Handler, /* BusFault */
	(uintptr_t)Fault_Handler, /* UsageFault */
};
