/*
 * step_count.c: a QEMU TCG plugin that counts the guest instructions of each model step.
 *
 * It counts every executed instruction (an inline add per instruction) and takes a snapshot
 * of the count when execution reaches the first instruction of the begin marker and again at
 * the first instruction of the end marker (ringtire_step_begin / ringtire_step_end in
 * firmware-example/src/markers.rs). Each end snapshot minus the begin snapshot before it is
 * the instruction count of one step: the begin marker's few instructions, the step, and the
 * return to the caller. Exact and repeatable: it counts instructions, not time.
 *
 * Arguments: begin=ADDR,end=ADDR (the markers' addresses, e.g. from llvm-nm; the Thumb bit is
 * ignored), out=FILE (one count per line, in step order), and up to 8 exclude=ADDR+LEN: code
 * ranges whose instructions are not counted. Exclude the period timer's interrupt handler
 * (SysTick): under QEMU its ticks land at host-timing-dependent points, and counting them would
 * make the per-step counts vary from run to run. A summary goes to stderr. Optionally
 * profile=FILE writes "ADDRESS COUNT" lines: how often each instruction ran inside the steps
 * (slower: one callback per instruction); map the addresses to functions with llvm-nm.
 *
 * Build: gcc -O2 -shared -fPIC -o libstep_count.so step_count.c
 * Run:   qemu-system-arm ... -plugin ./libstep_count.so,begin=0x...,end=0x...,out=counts.txt
 *
 * Debian's QEMU 7.2 ships no qemu-plugin.h, so the few functions of the plugin API (version 1,
 * QEMU 7.2) used here are declared below, as in QEMU's include/qemu/qemu-plugin.h.
 */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- The plugin API subset (QEMU 7.2, QEMU_PLUGIN_VERSION 1). ---- */
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags {
    QEMU_PLUGIN_CB_NO_REGS,
    QEMU_PLUGIN_CB_R_REGS,
    QEMU_PLUGIN_CB_RW_REGS,
};
enum qemu_plugin_op {
    QEMU_PLUGIN_INLINE_ADD_U64,
};
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id,
                                           qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op, void *ptr,
                                                uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb,
                                    void *userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;
/* ---- End of the API subset. ---- */

static uint64_t executed;      /* every instruction executed (one vCPU) */
static uint64_t begin_addr, end_addr;
static uint64_t at_begin;
static bool in_step;
static uint64_t *counts;
static size_t n_counts, cap_counts;
static unsigned long long unmatched_ends, nested_begins;
static const char *out_path;
static const char *profile_path;
struct site {
    uint64_t pc;
    uint64_t count;
    struct site *next;
};
static struct site *sites;
static uint64_t excl_lo[8], excl_hi[8];
static int n_excl;

static bool excluded(uint64_t pc)
{
    for (int k = 0; k < n_excl; k++) {
        if (pc >= excl_lo[k] && pc < excl_hi[k]) {
            return true;
        }
    }
    return false;
}

static void on_begin(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    (void)udata;
    if (in_step) {
        nested_begins++;
    }
    in_step = true;
    at_begin = executed;
}

static void on_end(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    (void)udata;
    if (!in_step) {
        unmatched_ends++;
        return;
    }
    in_step = false;
    if (n_counts == cap_counts) {
        size_t cap = cap_counts ? 2 * cap_counts : 16384;
        uint64_t *p = realloc(counts, cap * sizeof *p);
        if (!p) {
            fprintf(stderr, "step_count: out of memory\n");
            exit(2);
        }
        counts = p;
        cap_counts = cap;
    }
    counts[n_counts++] = executed - at_begin;
}

static void on_insn(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    if (in_step) {
        ((struct site *)udata)->count++;
    }
}

/* One site per translated instruction (a retranslation adds another; the dump sums them). */
static struct site *new_site(uint64_t pc)
{
    struct site *s = calloc(1, sizeof *s);
    if (!s) {
        fprintf(stderr, "step_count: out of memory\n");
        exit(2);
    }
    s->pc = pc;
    s->next = sites;
    sites = s;
    return s;
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t pc = qemu_plugin_insn_vaddr(insn);
        /* The snapshot callbacks are registered before the count of the same instruction, at
         * both markers alike: each difference counts [begin, end). */
        if (pc == begin_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
        } else if (pc == end_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        if (!excluded(pc)) {
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                       &executed, 1);
            if (profile_path) {
                qemu_plugin_register_vcpu_insn_exec_cb(insn, on_insn, QEMU_PLUGIN_CB_NO_REGS,
                                                       new_site(pc));
            }
        }
    }
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

static void at_exit(qemu_plugin_id_t id, void *udata)
{
    (void)id;
    (void)udata;
    if (out_path) {
        FILE *f = fopen(out_path, "w");
        if (!f) {
            fprintf(stderr, "step_count: cannot write %s\n", out_path);
        } else {
            for (size_t i = 0; i < n_counts; i++) {
                fprintf(f, "%" PRIu64 "\n", counts[i]);
            }
            fclose(f);
        }
    }
    if (profile_path) {
        FILE *f = fopen(profile_path, "w");
        if (!f) {
            fprintf(stderr, "step_count: cannot write %s\n", profile_path);
        } else {
            for (struct site *p = sites; p; p = p->next) {
                if (p->count) {
                    fprintf(f, "%" PRIx64 " %" PRIu64 "\n", p->pc, p->count);
                }
            }
            fclose(f);
        }
    }
    if (n_counts == 0) {
        fprintf(stderr, "step_count: no steps seen (begin=0x%" PRIx64 ", end=0x%" PRIx64 ")\n",
                begin_addr, end_addr);
        return;
    }
    uint64_t *s = malloc(n_counts * sizeof *s);
    if (!s) {
        return;
    }
    memcpy(s, counts, n_counts * sizeof *s);
    qsort(s, n_counts, sizeof *s, cmp_u64);
    long double sum = 0;
    for (size_t i = 0; i < n_counts; i++) {
        sum += s[i];
    }
    size_t imax = 0;
    for (size_t i = 1; i < n_counts; i++) {
        if (counts[i] > counts[imax]) {
            imax = i;
        }
    }
    fprintf(stderr,
            "step_count: %zu steps; instructions per step: min %" PRIu64 ", median %" PRIu64
            ", mean %.1Lf, max %" PRIu64 " (step %zu); total executed %" PRIu64
            " (outside %d excluded ranges); unmatched ends %llu, nested begins %llu\n",
            n_counts, s[0], s[n_counts / 2], sum / n_counts, s[n_counts - 1], imax, executed,
            n_excl, unmatched_ends, nested_begins);
    free(s);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                                const qemu_info_t *info,
                                                                int argc, char **argv)
{
    (void)info;
    bool have_begin = false, have_end = false;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "begin=", 6) == 0) {
            begin_addr = strtoull(a + 6, NULL, 0) & ~(uint64_t)1;
            have_begin = true;
        } else if (strncmp(a, "end=", 4) == 0) {
            end_addr = strtoull(a + 4, NULL, 0) & ~(uint64_t)1;
            have_end = true;
        } else if (strncmp(a, "exclude=", 8) == 0 && n_excl < 8) {
            char *rest;
            uint64_t lo = strtoull(a + 8, &rest, 0) & ~(uint64_t)1;
            if (*rest != '+') {
                fprintf(stderr, "step_count: exclude=ADDR+LEN, got %s\n", a);
                return -1;
            }
            excl_lo[n_excl] = lo;
            excl_hi[n_excl] = lo + strtoull(rest + 1, NULL, 0);
            n_excl++;
        } else if (strncmp(a, "profile=", 8) == 0) {
            profile_path = a + 8;
        } else if (strncmp(a, "out=", 4) == 0) {
            out_path = a + 4;
        } else {
            fprintf(stderr, "step_count: unknown argument %s (begin=ADDR,end=ADDR,out=FILE)\n", a);
            return -1;
        }
    }
    if (!have_begin || !have_end || begin_addr == end_addr) {
        fprintf(stderr, "step_count: give begin=ADDR and end=ADDR, two different addresses\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
