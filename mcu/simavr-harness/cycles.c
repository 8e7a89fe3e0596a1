/* Runs an AVR ELF in libsimavr and reports, for the cost harness:
 *   "region <k> cycles=<n>"  for every GPIOR0 write of 1 (start) then 2 (end),
 *   "checksum 0x<8 hex>"     for every four bytes written to GPIOR1 (little endian),
 *   "done" at GPIOR0 = 0xFF, "PANIC" at 0xEE (exit status 3).
 * Cycles are simavr's cycle counter (true ATmega328P cycles); the OUT of the start marker
 * is inside the region, the empty-step baseline region removes it.
 * build: gcc -O2 -o cycles cycles.c -lsimavr        (Debian: libsimavr-dev)
 * usage: cycles fw.elf [mcu=atmega328p] [max_cycles]                                   */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

static int done, region, in_region;
static avr_cycle_count_t start;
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
    if (v == 1) { start = avr->cycle; in_region = 1; }
    else if (v == 2 && in_region) {
        printf("region %d cycles=%llu\n", region++, (unsigned long long)(avr->cycle - start));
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
    int st = cpu_Running;
    while (!done && st != cpu_Done && st != cpu_Crashed && avr->cycle < max_cycles) st = avr_run(avr);
    fflush(stdout);
    if (!done) {
        fprintf(stderr, "stopped without end marker (state %d) at cycle %llu\n", st,
                (unsigned long long)avr->cycle);
        return 1;
    }
    return done == 1 ? 0 : 3;
}
