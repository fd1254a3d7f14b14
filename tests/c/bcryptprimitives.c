/* A stand-in for Windows' bcryptprimitives.dll, for the tests under Wine only: never shipped.
 * Rust's standard library (1.78 and later) draws its random keys from ProcessPrng in
 * bcryptprimitives.dll, which Windows 10 and later have and Wine 8 lacks. This one forwards to
 * RtlGenRandom (advapi32's SystemFunction036). scripts/c_harness.py builds it beside the
 * harness, where the loader looks first. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
