#include "service/qp/dense_cholesky.h"

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

// Eigen's packet types (__m512d, …) as template arguments: their alignment attributes do
// not take part in the type, which is what is wanted here.
#pragma GCC diagnostic ignored "-Wignored-attributes"

namespace quadmpc::qp {
namespace {

// The widest SIMD packet of doubles Eigen supports on this target (8 with AVX-512,
// 4 with AVX, 2 with SSE2).
using Packet = Eigen::internal::packet_traits<double>::type;
constexpr int kPacket = Eigen::internal::packet_traits<double>::size;
// Half of it (the same as Packet with SSE2), for the rows left over below full packets.
using HalfPacket = Eigen::internal::unpacket_traits<Packet>::half;
constexpr int kHalfPacket = Eigen::internal::unpacket_traits<HalfPacket>::size;

double* Column(double* L, int ld, int j) { return L + static_cast<std::ptrdiff_t>(j) * ld; }

// L(row : row + kPackets·size(P), j0 : j0 + kCols) −= L(row :, 0 : j0) · L(j0 : j0 + kCols, 0 : j0)ᵀ,
// skipping the entries above the diagonal when the row block holds it (row == j0).
template <typename P, int kPackets, int kCols>
void UpdateRowBlock(double* L, int ld, int row, int j0) {
  using Eigen::internal::pmadd;
  using Eigen::internal::pset1;
  constexpr int kSize = Eigen::internal::unpacket_traits<P>::size;
  P acc[kCols][kPackets];
  for (int c = 0; c < kCols; ++c) {
    for (int r = 0; r < kPackets; ++r) acc[c][r] = pset1<P>(0.0);
  }
  const double* a = L + row;
  const double* b = L + j0;
  for (int k = 0; k < j0; ++k, a += ld, b += ld) {
    P a_k[kPackets];
    for (int r = 0; r < kPackets; ++r) a_k[r] = Eigen::internal::ploadu<P>(a + r * kSize);
    for (int c = 0; c < kCols; ++c) {
      const P b_ck = pset1<P>(b[c]);
      for (int r = 0; r < kPackets; ++r) acc[c][r] = pmadd(a_k[r], b_ck, acc[c][r]);
    }
  }
  double* out = Column(L, ld, j0) + row;
  if (row != j0) {
    for (int c = 0; c < kCols; ++c) {
      for (int r = 0; r < kPackets; ++r) {
        double* o = out + static_cast<std::ptrdiff_t>(c) * ld + r * kSize;
        Eigen::internal::pstoreu(o,
                                 Eigen::internal::psub(Eigen::internal::ploadu<P>(o), acc[c][r]));
      }
    }
    return;
  }
  // Diagonal block: only the entries on or below the diagonal.
  for (int c = 0; c < kCols; ++c) {
    double sum[kPackets * kSize];
    for (int r = 0; r < kPackets; ++r) Eigen::internal::pstoreu(sum + r * kSize, acc[c][r]);
    for (int r = c; r < kPackets * kSize; ++r)
      out[static_cast<std::ptrdiff_t>(c) * ld + r] -= sum[r];
  }
}

// The same for a single row (the rows left over below the last full packet).
template <int kCols>
void UpdateRow(double* L, int ld, int row, int j0) {
  double acc[kCols] = {};
  const double* a = L + row;
  const double* b = L + j0;
  for (int k = 0; k < j0; ++k, a += ld, b += ld) {
    for (int c = 0; c < kCols; ++c) acc[c] += *a * b[c];
  }
  for (int c = 0; c < kCols && j0 + c <= row; ++c) Column(L, ld, j0 + c)[row] -= acc[c];
}

// Factors columns j0 .. j0 + kCols − 1, the columns left of j0 being factored already.
template <int kCols>
bool FactorPanel(double* L, int n, int ld, int j0) {
  if (j0 > 0) {
    int row = j0;
    // 2 packets × kCols accumulators must fit the registers (32 with AVX-512, else 16).
    if (kPacket >= 8 || kCols <= 4) {
      for (; row + 2 * kPacket <= n; row += 2 * kPacket)
        UpdateRowBlock<Packet, 2, kCols>(L, ld, row, j0);
    }
    for (; row + kPacket <= n; row += kPacket) UpdateRowBlock<Packet, 1, kCols>(L, ld, row, j0);
    if (kHalfPacket < kPacket && row + kHalfPacket <= n) {
      UpdateRowBlock<HalfPacket, 1, kCols>(L, ld, row, j0);
      row += kHalfPacket;
    }
    for (; row < n; ++row) UpdateRow<kCols>(L, ld, row, j0);
  }
  double* column[kCols];
  for (int c = 0; c < kCols; ++c) column[c] = Column(L, ld, j0 + c);
  // The diagonal block, right-looking.
  double inverse[kCols];
  for (int c = 0; c < kCols; ++c) {
    const int j = j0 + c;
    for (int p = 0; p < c; ++p) {
      const double factor = column[p][j];
      for (int i = j; i < j0 + kCols; ++i) column[c][i] -= column[p][i] * factor;
    }
    const double pivot = column[c][j];
    if (!(pivot > 0.0)) return false;
    const double d = std::sqrt(pivot);
    inverse[c] = 1.0 / d;  // a multiply per entry instead of a division
    column[c][j] = d;
    for (int i = j + 1; i < j0 + kCols; ++i) column[c][i] *= inverse[c];
  }
  // The rows below it: L(i, panel) ← L(i, panel) · L_panel⁻ᵀ, one pass over the rows.
  double l[kCols][kCols];
  for (int c = 0; c < kCols; ++c) {
    for (int p = 0; p < c; ++p) l[c][p] = column[p][j0 + c];
  }
  int i = j0 + kCols;
  {
    using namespace Eigen::internal;
    Packet l_packet[kCols][kCols];  // −l
    Packet inverse_packet[kCols];
    for (int c = 0; c < kCols; ++c) {
      inverse_packet[c] = pset1<Packet>(inverse[c]);
      for (int p = 0; p < c; ++p) l_packet[c][p] = pset1<Packet>(-l[c][p]);
    }
    for (; i + kPacket <= n; i += kPacket) {
      Packet r[kCols];
      for (int c = 0; c < kCols; ++c) {
        Packet value = ploadu<Packet>(column[c] + i);
        for (int p = 0; p < c; ++p) value = pmadd(r[p], l_packet[c][p], value);
        r[c] = pmul(value, inverse_packet[c]);
        pstoreu(column[c] + i, r[c]);
      }
    }
  }
  for (; i < n; ++i) {
    double r[kCols];
    for (int c = 0; c < kCols; ++c) {
      double value = column[c][i];
      for (int p = 0; p < c; ++p) value -= r[p] * l[c][p];
      r[c] = value * inverse[c];
      column[c][i] = r[c];
    }
  }
  return true;
}

template <int kWidth>
bool Factor(double* L, int n, int ld) {
  int j0 = 0;
  for (; j0 + kWidth <= n; j0 += kWidth) {
    if (!FactorPanel<kWidth>(L, n, ld, j0)) return false;
  }
  for (; j0 + 2 <= n; j0 += 2) {
    if (!FactorPanel<2>(L, n, ld, j0)) return false;
  }
  return j0 == n || FactorPanel<1>(L, n, ld, j0);
}

}  // namespace

bool CholeskyInPlace(double* L, int n, int ld) {
  // Panel width: 4 columns × 2 packets of rows = 8 accumulators (fits 16 registers).
  // For a larger matrix 8 columns halve the passes over the factored part: with 2 packets
  // of rows (16 accumulators) under AVX-512, 1 packet under AVX; measured 0.8x the time
  // at n = 240 with AVX-512 and 0.7x with AVX2 (with SSE2 it was slower: kept at 4).
  if (kPacket >= 4 && n > 96) return Factor<8>(L, n, ld);
  return Factor<4>(L, n, ld);
}

}  // namespace quadmpc::qp
