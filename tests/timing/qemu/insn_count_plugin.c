/* A qemu-user TCG plugin that counts the guest instructions executed between a call of
 * timing_qemu_begin() and the next call of timing_qemu_end() (callgrind_count.hpp, built with
 * TIMING_QEMU_MARKERS), and prints one line "qemu-count <n>" per such sample on stderr, in
 * order. Every translated block adds its instruction count to a counter when it runs (inline, no
 * helper call); the blocks that start the two marker functions (found by their symbol) snapshot
 * it. A sample includes the few instructions of the marker calls themselves.
 *
 * Written against the plugin C API of QEMU 7.2 (API version 1): Debian ships qemu-user with
 * plugin support (-plugin) but neither the example plugins nor qemu-plugin.h, so the handful of
 * declarations used here are stated below. Build: gcc -shared -fPIC -O2 -o libinsncount.so
 * insn_count_plugin.c; run: qemu-aarch64 -L /usr/aarch64-linux-gnu -plugin ./libinsncount.so prog.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
const char* qemu_plugin_insn_symbol(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op,
                                              void* ptr, uint64_t imm);
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb* tb, qemu_plugin_vcpu_udata_cb_t cb,
                                          enum qemu_plugin_cb_flags flags, void* userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t executed; /* guest instructions so far (one vCPU: qemu-user, one thread) */
static uint64_t begin_at;
static int begin_marker, end_marker;

static void on_begin(unsigned int vcpu, void* udata) {
  (void)vcpu;
  (void)udata;
  begin_at = executed;
}

static void on_end(unsigned int vcpu, void* udata) {
  (void)vcpu;
  (void)udata;
  fprintf(stderr, "qemu-count %llu\n", (unsigned long long)(executed - begin_at));
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  if (n == 0) return;
  const char* sym = qemu_plugin_insn_symbol(qemu_plugin_tb_get_insn(tb, 0));
  /* The marker's block: its callback runs before the block, so a sample starts after the
   * begin marker's entry and ends at the end marker's entry. */
  if (sym != NULL && strcmp(sym, "timing_qemu_begin") == 0)
    qemu_plugin_register_vcpu_tb_exec_cb(tb, on_begin, QEMU_PLUGIN_CB_NO_REGS, &begin_marker);
  else if (sym != NULL && strcmp(sym, "timing_qemu_end") == 0)
    qemu_plugin_register_vcpu_tb_exec_cb(tb, on_end, QEMU_PLUGIN_CB_NO_REGS, &end_marker);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &executed, n);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const struct qemu_info_t* info,
                                                               int argc, char** argv) {
  (void)info;
  (void)argc;
  (void)argv;
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  return 0;
}
