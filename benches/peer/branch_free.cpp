// Branch-free C++ peer of the Haeufle et al. (2014) MTC model: the "hardware limit"
// reference of the performance issue. Written from docs/reference/model.md#evaluation-order
// (steps 1-10, flexor set, the authors' conventions) and the paper's Eq. 1-19.
//
// Every branch of the model is computed and selected with a ternary on doubles, so that
// GCC vectorises the single state loop (`#pragma omp simd`, compile with -fopenmp-simd).
//
//   branch_free [n=1000000] [passes=15]  ->  "<LABEL> <median ns/state> <min ns/state>"
//   branch_free --dump K                 ->  CSV of the first K states and both outputs
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

// glibc declares the libmvec variants of exp (_ZGV?N?v_exp) only under __FAST_MATH__,
// which we do not want (it changes results). Declaring the SIMD variant here lets GCC
// call _ZGVeN8v_exp / _ZGVdN4v_exp with -fopenmp-simd and no other flag. Without
// -fopenmp-simd the pragma is ignored and exp stays scalar.
#pragma omp declare simd notinbranch
extern "C" double exp(double) noexcept;

#ifndef LABEL
#define LABEL branch_free
#endif
#define STR2(x) #x
#define STR(x) STR2(x)

namespace {

// Flexor parameter set of the 2014 publication (docs/reference/model.md#muscle-parameters), SI
// units.
struct Flexor {
    double f_max = 1420.0, l_ce_opt = 0.092;
    double dw_des = 0.35, dw_asc = 0.35;   // nu_CE,des = 1.5, nu_CE,asc = 3.0 (hard-coded)
    double a_rel0 = 0.25, b_rel0 = 2.25, s_e = 2.0, f_e = 1.5;
    double l_pee0_rel = 0.9, nu_pee = 2.5, f_pee = 2.0;  // nu_PEE = 2.5 (hard-coded below)
    double l_see0 = 0.172, du_see_nll = 0.0425, du_see_l = 0.017, df_see0 = 568.0;
    double d_se = 0.3, r_se = 0.01, q_0 = 0.001;
};

// Derived constants, exactly as coded by the authors (docs/reference/model.md#derived-constants).
struct Consts {
    double f_max, inv_f_max, l_ce_opt, inv_l_ce_opt, inv_w_des, inv_w_asc;
    double a_rel0, b_rel0, s_e, f_e;
    double l_pee0, k_pee;
    double l_see0, l_see_nll, k_see_nl, k_see_l, df_see0;
    double d_se_max, r_se;
};

Consts derive(const Flexor& p) {
    Consts c;
    c.f_max = p.f_max;
    c.inv_f_max = 1.0 / p.f_max;
    c.l_ce_opt = p.l_ce_opt;
    c.inv_l_ce_opt = 1.0 / p.l_ce_opt;
    c.inv_w_des = 1.0 / p.dw_des;
    c.inv_w_asc = 1.0 / p.dw_asc;
    c.a_rel0 = p.a_rel0;
    c.b_rel0 = p.b_rel0;
    c.s_e = p.s_e;
    c.f_e = p.f_e;
    c.l_pee0 = p.l_pee0_rel * p.l_ce_opt;
    c.k_pee = p.f_pee * p.f_max / std::pow(p.l_ce_opt * (p.dw_des + 1.0 - p.l_pee0_rel), p.nu_pee);
    c.l_see0 = p.l_see0;
    c.l_see_nll = (1.0 + p.du_see_nll) * p.l_see0;
    const double nu_see = p.du_see_nll / p.du_see_l;  // = 2.5 exactly in binary64
    c.k_see_nl = p.df_see0 / std::pow(p.du_see_nll * p.l_see0, nu_see);
    c.k_see_l = p.df_see0 / (p.du_see_l * p.l_see0);
    c.df_see0 = p.df_see0;
    c.d_se_max = p.d_se * p.f_max * p.a_rel0 / (p.l_ce_opt * p.b_rel0);
    c.r_se = p.r_se;
    return c;
}

// One pass over n states (structure of arrays), two outputs per state.
__attribute__((noinline)) void evaluate(const Consts& k, std::size_t n,
                                        const double* __restrict l_ce_v,
                                        const double* __restrict l_mtc_v,
                                        const double* __restrict dot_l_mtc_v,
                                        const double* __restrict q_v,
                                        double* __restrict dot_l_ce_out,
                                        double* __restrict f_mtc_out) {
    const Consts c = k;  // local copy: loop-invariant broadcasts
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
        const double l_ce = l_ce_v[i], l_mtc = l_mtc_v[i], v = dot_l_mtc_v[i], q = q_v[i];
        // 1. Eq. 2: both limbs, exponent selected, one exp.
        const double stretch = l_ce * c.inv_l_ce_opt - 1.0;
        const double xd = std::fabs(stretch * c.inv_w_des);
        const double xa = std::fabs(stretch * c.inv_w_asc);
        const bool descending = l_ce >= c.l_ce_opt;
        const double power = descending ? xd * std::sqrt(xd) : xa * xa * xa;  // 1.5 / 3
        const double f_isom = std::exp(-power);
        // 2. Eq. 12: PEE, zero below l_PEE,0 (nu_PEE = 2.5).
        const double dp = l_ce - c.l_pee0;
        const double dpp = dp > 0.0 ? dp : 0.0;
        const double f_pee = dp < 0.0 ? 0.0 : c.k_pee * (dpp * dpp * std::sqrt(dpp));
        // 3. Eq. 14: SEE, l_SEE = |l_MTC - l_CE|, three regions (nu_SEE = 2.5).
        const double l_see = std::fabs(l_mtc - l_ce);
        const double ds = l_see - c.l_see0;
        const double dsp = ds > 0.0 ? ds : 0.0;
        const double f_nl = c.k_see_nl * (dsp * dsp * std::sqrt(dsp));
        const double f_lin = c.df_see0 + c.k_see_l * (l_see - c.l_see_nll);
        const double f_see = l_see <= c.l_see0 ? 0.0 : (l_see < c.l_see_nll ? f_nl : f_lin);
        // Shared terms of Eq. 17-18.
        const double qf = q * f_isom;
        const double pee_rel = f_pee * c.inv_f_max;
        const double damping = c.d_se_max * (c.r_se + (1.0 - c.r_se) * (qf + pee_rel));
        const double see_minus_pee = f_see - f_pee;
        const double iso_excess = see_minus_pee - c.f_max * qf;
        // 4. Concentric Hill parameters, Eq. 4-7.
        const double l_a = l_ce < c.l_ce_opt ? 1.0 : f_isom;
        const double a_c = c.a_rel0 * l_a * (1.0 + 3.0 * q) * 0.25;
        const double b_c = c.b_rel0 * (3.0 + 4.0 * q) * (1.0 / 7.0);
        // 5.-6. Eq. 16-19, concentric root (-), the form of the authors' code.
        const double lb_c = c.l_ce_opt * b_c;
        const double d0_c = lb_c * damping;
        const double c2_c = c.d_se_max * (c.r_se - (a_c - pee_rel) * (1.0 - c.r_se));
        const double c1_c = -(c2_c * v + d0_c + see_minus_pee + c.f_max * a_c);
        const double c0_c = d0_c * v + lb_c * iso_excess;
        const double disc_c = c1_c * c1_c - 4.0 * c2_c * c0_c;
        const double sq_c = std::sqrt(disc_c > 0.0 ? disc_c : 0.0);
        const double root_c = disc_c < 0.0 ? 0.0 : (-c1_c - sq_c) / (2.0 * c2_c);
        // 7. Eccentric parameters (Eq. 10-11) and root (+), always computed, used where
        //    the concentric root is > 0.
        const double a_e = -c.f_e * qf;
        const double b_e = b_c * qf * (1.0 - c.f_e) / (c.s_e * (qf + a_c));
        const double lb_e = c.l_ce_opt * b_e;
        const double d0_e = lb_e * damping;
        const double c2_e = c.d_se_max * (c.r_se - (a_e - pee_rel) * (1.0 - c.r_se));
        const double c1_e = -(c2_e * v + d0_e + see_minus_pee + c.f_max * a_e);
        const double c0_e = d0_e * v + lb_e * iso_excess;
        const double disc_e = c1_e * c1_e - 4.0 * c2_e * c0_e;
        const double sq_e = std::sqrt(disc_e > 0.0 ? disc_e : 0.0);
        const double root_e = disc_e < 0.0 ? 0.0 : (-c1_e + sq_e) / (2.0 * c2_e);
        const bool eccentric = root_c > 0.0;
        const double dot_l_ce = eccentric ? root_e : root_c;
        const double a = eccentric ? a_e : a_c;
        const double lb = eccentric ? lb_e : lb_c;
        // 8. Eq. 3 / 8: F_CE = F_max ((q F_isom + A)/(1 - dl/(l_opt B)) - A).
        const double f_ce = c.f_max * ((qf + a) * lb / (lb - dot_l_ce) - a);
        // 9.-10. Eq. 13: SDE, F_MTC = F_SEE + F_SDE.
        const double f_sde = c.d_se_max * ((1.0 - c.r_se) * (f_ce + f_pee) * c.inv_f_max + c.r_se) *
                             (v - dot_l_ce);
        dot_l_ce_out[i] = dot_l_ce;
        f_mtc_out[i] = f_see + f_sde;
    }
}

// The Rust bench's workload (crates/hill-core/benches/support/workload.rs), bit for bit.
// Rust never fuses a*b+c; GCC does by default where FMA exists (-march=native), so
// contraction is switched off for the generator (only: the kernel may use FMA).
struct Workload {
    std::vector<double> l_ce, l_mtc, dot_l_mtc, q;
};

__attribute__((optimize("fp-contract=off"))) Workload mixed_states(const Flexor& p,
                                                                   std::size_t n) {
    std::uint64_t s = 0x2014;
    auto next = [&s]() {
        s += 0x9e3779b97f4a7c15ULL;
        std::uint64_t z = s;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return static_cast<double>(z ^ (z >> 31)) / 18446744073709551616.0;  // 2^64
    };
    Workload w;
    w.l_ce.resize(n);
    w.l_mtc.resize(n);
    w.dot_l_mtc.resize(n);
    w.q.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double l_ce = (0.5 + 1.1 * next()) * p.l_ce_opt;
        w.l_ce[i] = l_ce;
        w.l_mtc[i] = l_ce + (0.98 + 0.12 * next()) * p.l_see0;
        w.dot_l_mtc[i] = 3.0 * next() - 1.5;
        w.q[i] = std::pow(p.q_0, next());
    }
    return w;
}

std::size_t parse_count(const char* s, const char* what) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || v == 0) {
        std::fprintf(stderr, "branch_free: invalid %s '%s'\n", what, s);
        std::exit(2);
    }
    return static_cast<std::size_t>(v);
}

}  // namespace

int main(int argc, char** argv) {
    const Flexor p;
    const Consts c = derive(p);

    if (argc >= 2 && std::strcmp(argv[1], "--dump") == 0) {
        if (argc != 3) {
            std::fprintf(stderr, "usage: branch_free --dump K\n");
            return 2;
        }
        const std::size_t k = parse_count(argv[2], "K");
        const Workload w = mixed_states(p, k);
        std::vector<double> dot(k), f(k);
        evaluate(c, k, w.l_ce.data(), w.l_mtc.data(), w.dot_l_mtc.data(), w.q.data(), dot.data(),
                 f.data());
        std::printf("l_ce,l_mtc,dot_l_mtc,q,dot_l_ce,f_mtc\n");
        for (std::size_t i = 0; i < k; ++i)
            std::printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", w.l_ce[i], w.l_mtc[i],
                        w.dot_l_mtc[i], w.q[i], dot[i], f[i]);
        return 0;
    }

    if (argc > 3) {
        std::fprintf(stderr, "usage: branch_free [n=1000000] [passes=15] | --dump K\n");
        return 2;
    }
    const std::size_t n = argc >= 2 ? parse_count(argv[1], "n") : 1000000;
    const std::size_t passes = argc >= 3 ? parse_count(argv[2], "passes") : 15;
    const Workload w = mixed_states(p, n);
    std::vector<double> dot(n), f(n);
    // One untimed warm-up pass (page faults, caches), then the timed passes.
    evaluate(c, n, w.l_ce.data(), w.l_mtc.data(), w.dot_l_mtc.data(), w.q.data(), dot.data(),
             f.data());
    std::vector<double> ns(passes);
    double sink = 0.0;
    for (std::size_t r = 0; r < passes; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        evaluate(c, n, w.l_ce.data(), w.l_mtc.data(), w.dot_l_mtc.data(), w.q.data(), dot.data(),
                 f.data());
        const auto t1 = std::chrono::steady_clock::now();
        ns[r] = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n);
        sink += dot[r % n] + f[(7 * r) % n];
    }
    std::vector<double> sorted = ns;
    std::sort(sorted.begin(), sorted.end());
    const double median = passes % 2 ? sorted[passes / 2]
                                     : 0.5 * (sorted[passes / 2 - 1] + sorted[passes / 2]);
    std::printf("%s %.2f %.2f\n", STR(LABEL), median, sorted.front());
    if (!std::isfinite(sink)) std::fprintf(stderr, "branch_free: non-finite output\n");
    return 0;
}
