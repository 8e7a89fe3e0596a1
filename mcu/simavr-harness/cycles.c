/* Runs an AVR ELF in libsimavr and reports, for the cost harness:
 *   "region <k> cycles=<n>"  for every GPIOR0 write of 1 (start) then 2 (end),
 *   "checksum 0x<8 hex>"     for every four bytes written to GPIOR1 (little endian),
 *   "done" at GPIOR0 = 0xFF, "PANIC" at 0xEE or on a jump to the reset vector (exit status 3),
 *   "stack peak=<bytes> static=<bytes> free=<bytes>" at the end, and "STACK OVERFLOW" (exit
 *   status 4) when the stack reached .data/.bss. The stack pointer is sampled after every
 *   instruction; a region's "stack=" is its deepest point below the SP at its start marker.
 * Cycles are simavr's cycle counter (true ATmega328P cycles); the OUT of the start marker
 * is inside the region, the empty-step baseline region removes it.
 * build: gcc -O2 -o cycles cycles.c -lsimavr        (Debian: libsimavr-dev)
 * usage: cycles fw.elf [mcu=atmega328p] [max_cycles] [profile-file]
 * With a profile file: the cycles spent at each instruction address inside the regions,
 * written at the end as "0xADDR count cycles" (byte addresses, as avr-objdump prints).   */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

static int done, region, in_region;
static avr_cycle_count_t start;
static uint16_t sp_start, sp_min_region, sp_min = 0xFFFF;
static uint16_t sp(struct avr_t *avr) { return avr->data[R_SPL] | avr->data[R_SPH] << 8; }
static uint32_t word; static int nbytes;

static void on_gpior1(struct avr_t *avr, avr_io_addr_t addr, uint8_t v, void *p)
{
    (void)avr; (void)addr; (void)p;
    word |= (uint32_t)v << (8 * nbytes);
    if (++nbytes == 4) { printf("checksum 0x%08x\n", word); word = 0; nbytes = 0; }
}

static void on_gpior0(struct avr_t *avr, avr_io_addr_t addr, uint8_t v, void *p)
{
    (void)addr; (void)p;
    if (v == 1) { start = avr->cycle; in_region = 1; sp_start = sp_min_region = sp(avr); }
    else if (v == 2 && in_region) {
        printf("region %d cycles=%llu stack=%u\n", region++, (unsigned long long)(avr->cycle - start),
               (unsigned)(sp_start - sp_min_region));
        in_region = 0;
    } else if (v == 0xFF) { printf("done\n"); done = 1; }
    else if (v == 0xEE) { printf("PANIC\n"); done = 2; }
}

int main(int argc, char **argv)
{
    if (argc < 2) { fprintf(stderr, "usage: %s fw.elf [mcu] [max_cycles]\n", argv[0]); return 2; }
    const char *mcu = argc > 2 ? argv[2] : "atmega328p";
    unsigned long long max_cycles = argc > 3 ? strtoull(argv[3], 0, 0) : 4000000000ull;
    elf_firmware_t f;
    memset(&f, 0, sizeof f);
    if (elf_read_firmware(argv[1], &f)) { fprintf(stderr, "cannot read %s\n", argv[1]); return 1; }
    avr_t *avr = avr_make_mcu_by_name(mcu);
    if (!avr) { fprintf(stderr, "unknown mcu %s\n", mcu); return 1; }
    avr_init(avr);
    avr->frequency = 16000000;
    avr_load_firmware(avr, &f);
    avr_register_io_write(avr, 0x3E /* GPIOR0 */, on_gpior0, NULL);
    avr_register_io_write(avr, 0x4A /* GPIOR1 */, on_gpior1, NULL);
    const char *prof_path = argc > 4 ? argv[4] : NULL;
    uint64_t *prof_count = NULL, *prof_cycles = NULL;
    if (prof_path) {
        prof_count = calloc(65536, sizeof *prof_count);
        prof_cycles = calloc(65536, sizeof *prof_cycles);
    }
    int st = cpu_Running;
    /* The C runtime copies .data and clears .bss from RAMSTART = ioend + 1. */
    unsigned static_end = avr->ioend + 1 + f.datasize + f.bsssize;
    while (!done && st != cpu_Done && st != cpu_Crashed && avr->cycle < max_cycles) {
        uint32_t pc = avr->pc;
        avr_cycle_count_t c0 = avr->cycle;
        int was_in = in_region;
        st = avr_run(avr);
        if (prof_count && was_in && pc / 2 < 65536) {
            prof_count[pc / 2]++;
            prof_cycles[pc / 2] += avr->cycle - c0;
        }
        uint16_t s = sp(avr);
        if (s < sp_min) sp_min = s;
        if (s < sp_min_region) sp_min_region = s;
        /* A jump to the reset vector after start-up: a crash that would restart main. */
        if (avr->pc == 0 && avr->cycle > 16) { printf("PANIC (jump to the reset vector)\n"); done = 2; }
    }
    if (!done) printf("stopped at pc 0x%x (state %d), cycle %llu\n", avr->pc, st, (unsigned long long)avr->cycle);
    printf("stack peak=%u static=%u free=%d\n", (unsigned)(avr->ramend - sp_min),
           static_end - (avr->ioend + 1), (int)sp_min - (int)static_end);
    if (prof_count) {
        FILE *pf = fopen(prof_path, "w");
        if (pf) {
            for (unsigned i = 0; i < 65536; i++)
                if (prof_count[i])
                    fprintf(pf, "0x%x %llu %llu\n", i * 2, (unsigned long long)prof_count[i],
                            (unsigned long long)prof_cycles[i]);
            fclose(pf);
        }
    }
    if (sp_min < static_end) { printf("STACK OVERFLOW\n"); fflush(stdout); return 4; }
    fflush(stdout);
    if (!done) return 1;
    return done == 1 ? 0 : 3;
}
