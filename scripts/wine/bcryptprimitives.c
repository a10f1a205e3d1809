/* Test-only bcryptprimitives.dll for the Wine prefix of scripts/test-windows.
 *
 * Rust's standard library takes its random bytes from ProcessPrng in bcryptprimitives.dll,
 * which every Windows 10 and later has and Wine 8.0 lacks. This stand-in answers from
 * advapi32's RtlGenRandom (SystemFunction036) instead. It is built into the test prefix only
 * and never goes into an FMU. */
#include <windows.h>
#include <ntsecapi.h>

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        /* RtlGenRandom takes a 32-bit length. */
        ULONG n = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (!RtlGenRandom(data, n)) return FALSE;
        data += n;
        len -= n;
    }
    return TRUE;
}
