/* QEMU 7.2 TCG plugin (plugin API v1): count executed instructions and estimate
 * Cortex-M0 cycles (DDI0432C table 3-1, zero wait states, 1-cycle MULS) between
 * executions of two addresses.  Declares the few v1 API functions it uses itself,
 * because Debian ships no qemu-plugin.h.
 * Adapted from the recipe in ../shared/mcu-recipe for the inclino cost harness: prints
 * "region <k> insns=<n> cycles=<n>" for the k-th start..end pair (start counted from the
 * first instruction of bench_start, end at the first instruction of bench_end).
 * build: gcc -O2 -shared -fPIC -o libm0cycles.so m0cycles.c
 * use:   qemu-system-arm ... -plugin ./libm0cycles.so,start=0xADDR,end=0xADDR -d plugin -D log */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdbool.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb; struct qemu_plugin_insn; typedef struct qemu_info_t qemu_info_t;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t, struct qemu_plugin_tb *);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, qemu_plugin_vcpu_tb_trans_cb_t);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *, size_t);
const void *qemu_plugin_insn_data(const struct qemu_plugin_insn *);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *, qemu_plugin_vcpu_udata_cb_t,
                                            enum qemu_plugin_cb_flags, void *);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, qemu_plugin_udata_cb_t, void *);
void qemu_plugin_outs(const char *);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;

typedef struct { uint32_t addr; uint8_t cost; uint8_t cond; } Insn; /* cond: B<cc> */
static uint64_t start_pc, end_pc, n_calls = 1;
static uint64_t insns, cycles, s_insns, s_cycles, pend_fall; static int region;
/* profile=FILE: executions and cycles per instruction address inside the regions, written
 * at exit as "0xADDR count cycles" (a taken branch's extra cycles go to the branch). */
#define PROF_SIZE (1u << 20)
static const char *prof_path; static int in_region; static uint32_t pend_addr;
static uint64_t *prof_count, *prof_cycles;
static void prof_add(uint32_t addr, uint64_t c, int count)
{
    if (!prof_count || !in_region || addr / 2 >= PROF_SIZE) return;
    prof_count[addr / 2] += count; prof_cycles[addr / 2] += c;
}

static uint8_t m0_cost(uint16_t hw, size_t size, uint8_t *cond)
{
    *cond = 0;
    if (size == 4) return 4;                               /* BL, MRS, MSR, DMB, DSB, ISB */
    bool pc_dst = (((hw >> 4) & 8) | (hw & 7)) == 15;
    switch (hw >> 12) {
    case 0x4:
        if ((hw & 0xFF00) == 0x4700) return 3;             /* BX, BLX */
        if (((hw & 0xFF00) == 0x4400 || (hw & 0xFF00) == 0x4600) && pc_dst) return 3;
        if ((hw >> 11) == 9) return 2;                     /* LDR literal */
        return 1;                                          /* ALU, MULS */
    case 0x5: case 0x6: case 0x7: case 0x8: case 0x9: return 2;  /* LDR/STR */
    case 0xB:
        if ((hw & 0xFE00) == 0xB400) return 1 + __builtin_popcount(hw & 0x1FF);   /* PUSH */
        if ((hw & 0xFE00) == 0xBC00)
            return (hw & 0x100) ? 4 + __builtin_popcount(hw & 0xFF)             /* POP {..,PC} */
                                : 1 + __builtin_popcount(hw & 0xFF);
        return 1;
    case 0xC: return 1 + __builtin_popcount(hw & 0xFF);   /* LDM/STM */
    case 0xD: if (((hw >> 8) & 0xF) < 0xE) { *cond = 1; return 0; } return 1;
    case 0xE: return 3;                                    /* B */
    default: return 1;
    }
}

static void exec(unsigned int vcpu, void *ud)
{
    const Insn *in = ud; (void)vcpu;
    if (pend_fall) { /* B<cc> taken? */
        uint64_t c = (in->addr == pend_fall) ? 1 : 3;
        cycles += c; prof_add(pend_addr, c, 0); pend_fall = 0;
    }
    insns++;
    if (in->cond) { pend_fall = in->addr + 2; pend_addr = in->addr; prof_add(in->addr, 0, 1); }
    else { cycles += in->cost; prof_add(in->addr, in->cost, 1); }
    if (in->addr == start_pc) { s_insns = insns; s_cycles = cycles; in_region = 1; }
    else if (in->addr == end_pc) {
        in_region = 0;
        char buf[200];
        uint64_t di = insns - s_insns, dc = cycles - s_cycles;
        snprintf(buf, sizeof buf, "region %d insns=%llu cycles=%llu\n",
                 region++, (unsigned long long)di, (unsigned long long)dc);
        qemu_plugin_outs(buf);
    }
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    for (size_t i = 0; i < qemu_plugin_tb_n_insns(tb); i++) {
        struct qemu_plugin_insn *qi = qemu_plugin_tb_get_insn(tb, i);
        const uint8_t *d = qemu_plugin_insn_data(qi);
        /* Do not trust qemu_plugin_insn_size(): QEMU 7.2 appends the Thumb translator's
         * look-ahead halfword (page-crossing check) to the previous insn's data. */
        uint16_t h0 = d[0] | d[1] << 8;
        size_t sz = ((h0 >> 11) >= 0x1D) ? 4 : 2;
        Insn *in = calloc(1, sizeof *in);                  /* leaked per translation; fine */
        in->addr = (uint32_t)qemu_plugin_insn_vaddr(qi);
        in->cost = m0_cost(h0, sz, &in->cond);
        qemu_plugin_register_vcpu_insn_exec_cb(qi, exec, QEMU_PLUGIN_CB_NO_REGS, in);
    }
}

static void at_exit(qemu_plugin_id_t id, void *p)
{
    char buf[128]; (void)id; (void)p;
    snprintf(buf, sizeof buf, "total: %llu insns, %llu est. M0 cycles\n",
             (unsigned long long)insns, (unsigned long long)cycles);
    qemu_plugin_outs(buf);
    if (prof_count) {
        FILE *f = fopen(prof_path, "w");
        if (!f) return;
        for (uint32_t i = 0; i < PROF_SIZE; i++)
            if (prof_count[i] || prof_cycles[i])
                fprintf(f, "0x%x %llu %llu\n", i * 2, (unsigned long long)prof_count[i],
                        (unsigned long long)prof_cycles[i]);
        fclose(f);
    }
}

__attribute__((visibility("default")))
int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    for (int i = 0; i < argc; i++) {
        if (!strncmp(argv[i], "start=", 6)) start_pc = strtoull(argv[i] + 6, 0, 0) & ~1ull;
        else if (!strncmp(argv[i], "end=", 4)) end_pc = strtoull(argv[i] + 4, 0, 0) & ~1ull;
        else if (!strncmp(argv[i], "n=", 2)) n_calls = strtoull(argv[i] + 2, 0, 0);
        else if (!strncmp(argv[i], "profile=", 8)) prof_path = argv[i] + 8;
    }
    if (prof_path) {
        prof_count = calloc(PROF_SIZE, sizeof *prof_count);
        prof_cycles = calloc(PROF_SIZE, sizeof *prof_cycles);
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
