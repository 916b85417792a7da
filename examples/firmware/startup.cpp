// Minimal Cortex-M4F start-up: the vector table (initial stack pointer, reset), copying .data
// from flash, zeroing .bss, enabling the FPU (CP10, CP11), running static constructors, then
// firmware_main() (main.cpp), which never returns.
#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
[[noreturn]] void firmware_main();

[[noreturn]] void Reset_Handler() {
  const std::uint32_t* from = &_sidata;
  for (std::uint32_t* to = &_sdata; to < &_edata;) *to++ = *from++;
  for (std::uint32_t* to = &_sbss; to < &_ebss;) *to++ = 0;
  // CPACR (0xE000ED88): full access to CP10 and CP11, the single-precision FPU.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  asm volatile("dsb\n\tisb" ::: "memory");
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_main();
}

[[noreturn]] void Default_Handler() {
  for (;;) {
  }
}

// Initial stack pointer and the reset vector; the other exceptions of a real board would follow.
[[gnu::section(".isr_vector"), gnu::used]] const void* const g_vectors[] = {
    &_estack, reinterpret_cast<const void*>(&Reset_Handler),
    reinterpret_cast<const void*>(&Default_Handler),  // NMI
    reinterpret_cast<const void*>(&Default_Handler),  // HardFault
};
}
