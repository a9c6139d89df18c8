// One row of one Jacobi sweep of seed 002 eqs. (22)-(23), for one instruction set. Included by
// horn_schunck.cpp once per instruction set, inside its own namespace and under a
// `#pragma GCC target`, after it has defined there:
//   struct V       the vector type T and kLanes, load/store (aligned), loadu (unaligned), set1,
//                  add, mul, fma (a·b + c), fnma (c - a·b), select (lanes of a, or of b where
//                  the mask is set), lane_range (the mask of lanes [first, end)), and kShift
//                  with shift_in_prev ([p_last, c_0 .. c_n-2]) / shift_in_next ([c_1 .. c_n-1,
//                  n_0]) if neighbours are to be taken from registers rather than loaded;
//   kFused         fma/fnma are single-rounding (true) or a multiply then an add (false);
//   kOldMain, kOldTail
//                  widths of the main and the epilogue loop that GCC 12 gave the row loop of
//                  the previous kernel (sweep_row in horn_schunck.cpp) for this instruction set.
//
// Every cell is computed with the floating-point operations, in the order and with the
// roundings, of sweep_row as it was compiled (-O3 -ffp-contract=fast, one clone per instruction
// set), so that the result is bit for bit that of hs_iterate_reference(). Two details of that
// compiled code are kept on purpose:
//   - the two end cells of a row add the neighbours one after another (sweep_cell) while the
//     inner cells first add the rows above and below (the vertical sums);
//   - in the mean of eqs. (20)-(21) with corners (kHornSchunck), the compiler fused the 1/6
//     term into an FMA everywhere except in the cells its last two-wide loop handled, where it
//     fused the 1/12 term ("pair" cells, see row_shape()).
// Without FMA (kFused false) there is nothing to fuse and every cell is plain multiplies and
// adds.

// The columns of a row, as far as the roundings go.
struct Shape {
  int w = 0;
  int pair_begin = 0, pair_end = 0;  // inner cells in [pair_begin, pair_end) fuse the 1/12 term
};

inline Shape row_shape(int w) {
  Shape s;
  s.w = w;
  const int n = w - 2;  // inner cells 1 .. w - 2
  if (n <= 0) return s;
  // The previous kernel's loop: kOldMain-wide iterations, one kOldTail-wide epilogue if at least
  // that many cells were left, then two-wide pairs that always leave the last one or two cells
  // to the scalar loop.
  int j = 1 + (n / kOldMain) * kOldMain;
  if (w - 1 - j >= kOldTail) j += kOldTail;
  const int left = w - 1 - j;
  const int pairs = kFused && left >= 1 ? (left - 1) / 2 : 0;
  s.pair_begin = j;
  s.pair_end = j + 2 * pairs;
  return s;
}

inline float fused(float a, float b, float c) {  // a·b + c, rounded as the previous kernel did
  if constexpr (kFused) {
    return __builtin_fmaf(a, b, c);
  } else {
    return a * b + c;
  }
}

// seed 002 eqs. (20)-(23) for the end cell j of a row (0 or w - 1; neighbour columns jl, jr
// clamped to the row): the local mean (ū, v̄) of eqs. (20)-(21), its neighbours added one after
// another as sweep_cell adds them, then t = (Ix ū + Iy v̄ + It) / (α² + Ix² + Iy²),
// u' = ū - Ix t, v' = v̄ - Iy t (eqs. (22)-(23)), written with the per-cell constants
// cx = Ix/D, cy = Iy/D, ct = It/D.
template <bool kClassic>
inline void end_cell(const SweepRow& r, int j, int jl, int jr) {
  const float au = ((r.um[jl] + r.um[jr]) + r.uu[j]) + r.ud[j];  // edge neighbours
  const float av = ((r.vm[jl] + r.vm[jr]) + r.vu[j]) + r.vd[j];
  float ub, vb;
  if constexpr (kClassic) {
    const float bu = ((r.uu[jl] + r.uu[jr]) + r.ud[jl]) + r.ud[jr];  // corner neighbours
    const float bv = ((r.vu[jl] + r.vu[jr]) + r.vd[jl]) + r.vd[jr];
    // μ = (edge neighbours) / 6 + (corner neighbours) / 12 (Horn & Schunck 1981).
    ub = fused(au, 1.0f / 6.0f, bu * (1.0f / 12.0f));
    vb = fused(av, 1.0f / 6.0f, bv * (1.0f / 12.0f));
  } else {
    ub = au * 0.25f;
    vb = av * 0.25f;
  }
  const float t = fused(r.cx[j], ub, r.cy[j] * vb) + r.ct[j];
  r.uo[j] = fused(-r.ix[j], t, ub);  // eq. (22)
  r.vo[j] = fused(-r.iy[j], t, vb);  // eq. (23)
}

// seed 002 eqs. (20)-(23) for one row, with whole vectors from column 0 (kLanes cells each,
// aligned); the end cells 0 and w - 1 are then redone by end_cell(). The rows are padded (see
// SweepRow): the vectors read one vector after the last one (and, without kShift, the float
// before column 0), and write up to the end of the last one. The neighbours j - 1 and j + 1
// come from the vectors already loaded (V::kShift) or from unaligned loads, whichever the
// instruction set does faster; the values are the same.
template <bool kClassic>
void sweep_row_simd(const SweepRow& row, const Shape& s) {
  using T = typename V::T;
  constexpr int kL = V::kLanes;
  // A local copy: the stores through r.uo, r.vo cannot change it, so its pointers stay in
  // registers instead of being read again after every store.
  const SweepRow r = row;
  const int w = s.w;
  const T sixth = V::set1(1.0f / 6.0f), twelfth = V::set1(1.0f / 12.0f), quarter = V::set1(0.25f);
  // Vertical sums s = (row above) + (row below), the additions the previous kernel stored in
  // its scratch row; p: the vector before, c: this one, n: the next one. Before column 0 only
  // cell 0 reads p, and cell 0 is redone below: any values do.
  T su_c = V::add(V::load(r.uu), V::load(r.ud));
  T sv_c = V::add(V::load(r.vu), V::load(r.vd));
  T um_c = V::load(r.um), vm_c = V::load(r.vm);
  T su_p = su_c, sv_p = sv_c, um_p = um_c, vm_p = vm_c;
  for (int j = 0; j < w; j += kL) {
    const auto jz = static_cast<std::size_t>(j);
    const T su_n = V::add(V::load(r.uu + jz + kL), V::load(r.ud + jz + kL));
    const T sv_n = V::add(V::load(r.vu + jz + kL), V::load(r.vd + jz + kL));
    const T um_n = V::load(r.um + jz + kL), vm_n = V::load(r.vm + jz + kL);
    T um_l, um_r, vm_l, vm_r;
    if constexpr (V::kShift) {
      um_l = V::shift_in_prev(um_c, um_p);
      um_r = V::shift_in_next(um_c, um_n);
      vm_l = V::shift_in_prev(vm_c, vm_p);
      vm_r = V::shift_in_next(vm_c, vm_n);
    } else {
      um_l = V::loadu(r.um + jz - 1);
      um_r = V::loadu(r.um + jz + 1);
      vm_l = V::loadu(r.vm + jz - 1);
      vm_r = V::loadu(r.vm + jz + 1);
    }
    const T au = V::add(V::add(um_l, um_r), su_c);  // edge neighbours
    const T av = V::add(V::add(vm_l, vm_r), sv_c);
    T ub, vb;
    if constexpr (kClassic) {
      T su_l, su_r, sv_l, sv_r;
      if constexpr (V::kShift) {
        su_l = V::shift_in_prev(su_c, su_p);
        su_r = V::shift_in_next(su_c, su_n);
        sv_l = V::shift_in_prev(sv_c, sv_p);
        sv_r = V::shift_in_next(sv_c, sv_n);
      } else {
        su_l = V::add(V::loadu(r.uu + jz - 1), V::loadu(r.ud + jz - 1));
        su_r = V::add(V::loadu(r.uu + jz + 1), V::loadu(r.ud + jz + 1));
        sv_l = V::add(V::loadu(r.vu + jz - 1), V::loadu(r.vd + jz - 1));
        sv_r = V::add(V::loadu(r.vu + jz + 1), V::loadu(r.vd + jz + 1));
      }
      const T bu = V::add(su_l, su_r);  // corner neighbours
      const T bv = V::add(sv_l, sv_r);
      // μ = (edge neighbours) / 6 + (corner neighbours) / 12 (Horn & Schunck 1981).
      ub = V::fma(au, sixth, V::mul(bu, twelfth));
      vb = V::fma(av, sixth, V::mul(bv, twelfth));
      if (j + kL > s.pair_begin && j < s.pair_end) {
        const auto m = V::lane_range(std::max(s.pair_begin - j, 0), std::min(s.pair_end - j, kL));
        ub = V::select(m, ub, V::fma(bu, twelfth, V::mul(au, sixth)));
        vb = V::select(m, vb, V::fma(bv, twelfth, V::mul(av, sixth)));
      }
    } else {
      ub = V::mul(au, quarter);
      vb = V::mul(av, quarter);
    }
    const T t = V::add(V::fma(V::load(r.cx + jz), ub, V::mul(V::load(r.cy + jz), vb)), V::load(r.ct + jz));
    V::store(r.uo + jz, V::fnma(V::load(r.ix + jz), t, ub));  // eq. (22)
    V::store(r.vo + jz, V::fnma(V::load(r.iy + jz), t, vb));  // eq. (23)
    su_p = su_c;
    su_c = su_n;
    sv_p = sv_c;
    sv_c = sv_n;
    um_p = um_c;
    um_c = um_n;
    vm_p = vm_c;
    vm_c = vm_n;
  }
  if (w == 1) {
    end_cell<kClassic>(r, 0, 0, 0);
    return;
  }
  end_cell<kClassic>(r, 0, 0, 1);
  end_cell<kClassic>(r, w - 1, w - 2, w - 1);
}

// One row of one sweep (seed 002 eqs. (22)-(23)) from the three rows of the previous sweep
// around it; `w` >= 1 cells, rows padded as SweepRow says.
inline void sweep(const SweepRow& r, int w, bool classic) {
  const Shape s = row_shape(w);
  if (classic) {
    sweep_row_simd<true>(r, s);
  } else {
    sweep_row_simd<false>(r, s);
  }
}
