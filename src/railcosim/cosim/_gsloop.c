/* Gauss-Seidel macro step of the railcosim master, in C.
 *
 * For each instance in order: gather its inputs from the shared value array (mem),
 * fmi2SetReal, fmi2DoStep, fmi2GetReal into mem. The FMI functions are the instances'
 * own (function pointers bound by FMPy); the arrays are the master's, so this file only
 * removes the Python call overhead of the per-step loop. Returns -1 on success, or
 * 4*instance + phase (0 set, 1 doStep, 2 get) of the first call that returned a status
 * worse than fmi2Warning.
 */
#include <stddef.h>

typedef int (*rcs_set_fn)(void*, const unsigned int*, size_t, const double*);
typedef int (*rcs_step_fn)(void*, double, double, int);
typedef int (*rcs_get_fn)(void*, const unsigned int*, size_t, double*);

typedef struct {
    void* comp;
    rcs_set_fn set_real;
    rcs_step_fn do_step;
    rcs_get_fn get_real;
    const unsigned int* in_vr;
    size_t n_in;
    double* in_vals;
    const long long* in_src;
    const unsigned int* out_vr;
    size_t n_out;
    double* out_vals;
} rcs_gs_instance;

int rcs_gs_step(const rcs_gs_instance* insts, int n, const double* mem, double t, double h)
{
    int i;
    for (i = 0; i < n; i++) {
        const rcs_gs_instance* I = &insts[i];
        size_t k;
        for (k = 0; k < I->n_in; k++) I->in_vals[k] = mem[I->in_src[k]];
        if (I->n_in && I->set_real(I->comp, I->in_vr, I->n_in, I->in_vals) > 1) return 4 * i;
        if (I->do_step(I->comp, t, h, 1) > 1) return 4 * i + 1;
        if (I->n_out && I->get_real(I->comp, I->out_vr, I->n_out, I->out_vals) > 1)
            return 4 * i + 2;
    }
    return -1;
}
