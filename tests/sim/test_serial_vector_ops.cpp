// The serial vector's operations compiled with the project against SUNDIALS' own (the
// independent reference: nvector_serial.c's N_V*_Serial, and sundials_nvector.c's linear
// combination on a plain serial vector, which has no fused operation): the same bits in every
// special case of the coefficients and of the vectors' aliasing.
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "sim/engine/serial_vector_ops.hpp"
#include "sim/engine/sundials_handles.hpp"

namespace {

using gpsatt::sundials::Vector;

constexpr std::array<double, 5> kData1 = {0.7, -1.3e-3, 2.5e5, -0.0, 3.1415926535897931};
constexpr std::array<double, 5> kData2 = {-0.2, 7.7e-9, 1.0 / 3.0, 4.0, -2.7182818284590451};
constexpr std::array<double, 5> kData3 = {1e-300, -5.5, 0.125, 1.1, 9.81};

Vector make(SUNContext context, const std::array<double, 5>& values, bool project) {
  Vector v(N_VNew_Serial(5, context));
  if (project) gpsatt::use_project_serial_ops(v.get());
  for (std::size_t i = 0; i < values.size(); ++i)
    NV_Ith_S(v.get(), static_cast<sunindextype>(i)) = values[i];
  return v;
}

bool same(N_Vector a, N_Vector b) {
  for (sunindextype i = 0; i < NV_LENGTH_S(a); ++i) {
    if (std::bit_cast<std::uint64_t>(NV_Ith_S(a, i)) !=
        std::bit_cast<std::uint64_t>(NV_Ith_S(b, i)))
      return false;
  }
  return true;
}

const std::vector<double> kCoefficients = {1.0, -1.0, 0.0, 2.0, -2.0, 0.3, -0.3, 1.0 / 7.0};

}  // namespace

TEST_CASE("project serial vector ops: the linear sum's every case, the same bits as SUNDIALS'") {
  gpsatt::sundials::Context context;
  int compared = 0;
  for (const double a : kCoefficients) {
    for (const double b : kCoefficients) {
      for (int alias = 0; alias < 3; ++alias) {  // z apart, z = x, z = y
        Vector rx = make(context, kData1, false), ry = make(context, kData2, false);
        Vector rz = make(context, kData3, false);
        Vector px = make(context, kData1, true), py = make(context, kData2, true);
        Vector pz = make(context, kData3, true);
        N_Vector ref_z = alias == 1 ? rx.get() : alias == 2 ? ry.get() : rz.get();
        N_Vector our_z = alias == 1 ? px.get() : alias == 2 ? py.get() : pz.get();
        N_VLinearSum_Serial(a, rx.get(), b, ry.get(), ref_z);
        N_VLinearSum(a, px.get(), b, py.get(), our_z);
        INFO("a = " << a << ", b = " << b << ", alias " << alias);
        CHECK(same(ref_z, our_z));
        ++compared;
      }
    }
  }
  CHECK(compared == 192);
}

TEST_CASE("project serial vector ops: scale, const, WRMS norm and linear combination") {
  gpsatt::sundials::Context context;
  for (const double c : kCoefficients) {
    for (int in_place = 0; in_place < 2; ++in_place) {
      Vector rx = make(context, kData1, false), rz = make(context, kData3, false);
      Vector px = make(context, kData1, true), pz = make(context, kData3, true);
      N_VScale_Serial(c, rx.get(), in_place ? rx.get() : rz.get());
      N_VScale(c, px.get(), in_place ? px.get() : pz.get());
      INFO("c = " << c);
      CHECK(same(in_place ? rx.get() : rz.get(), in_place ? px.get() : pz.get()));
    }
  }
  Vector rc = make(context, kData1, false), pc = make(context, kData1, true);
  N_VConst_Serial(-0.25, rc.get());
  N_VConst(-0.25, pc.get());
  CHECK(same(rc.get(), pc.get()));
  Vector rw = make(context, kData2, false), pw = make(context, kData2, true);
  Vector rx = make(context, kData1, false), px = make(context, kData1, true);
  CHECK(std::bit_cast<std::uint64_t>(N_VWrmsNorm_Serial(rx.get(), rw.get())) ==
        std::bit_cast<std::uint64_t>(N_VWrmsNorm(px.get(), pw.get())));
  CHECK(std::bit_cast<std::uint64_t>(N_VWSqrSumLocal_Serial(rx.get(), rw.get())) ==
        std::bit_cast<std::uint64_t>(N_VWSqrSumLocal(px.get(), pw.get())));
  CHECK(N_VGetArrayPointer(px.get()) == NV_DATA_S(px.get()));
  // Linear combinations of 1 to 4 terms, into a vector apart or into the first term.
  const std::array<std::array<double, 5>, 4> data = {kData1, kData2, kData3, kData2};
  std::array<double, 4> c = {1.0, -0.5, 1.0 / 3.0, -1.0};
  for (int terms = 1; terms <= 4; ++terms) {
    for (int into_first = 0; into_first < 2; ++into_first) {
      for (const double c0 : {1.0, 0.6}) {
        c[0] = c0;
        std::vector<Vector> rv, pv;
        for (int i = 0; i < terms; ++i) {
          rv.push_back(make(context, data[static_cast<std::size_t>(i)], false));
          pv.push_back(make(context, data[static_cast<std::size_t>(i)], true));
        }
        Vector rz = make(context, kData3, false), pz = make(context, kData3, true);
        std::vector<N_Vector> ref_terms, our_terms;
        for (int i = 0; i < terms; ++i) {
          ref_terms.push_back(rv[static_cast<std::size_t>(i)].get());
          our_terms.push_back(pv[static_cast<std::size_t>(i)].get());
        }
        N_Vector ref_z = into_first ? ref_terms[0] : rz.get();
        N_Vector our_z = into_first ? our_terms[0] : pz.get();
        // The reference takes sundials_nvector.c's fallback: no fused operation.
        REQUIRE(ref_terms[0]->ops->nvlinearcombination == nullptr);
        N_VLinearCombination(terms, c.data(), ref_terms.data(), ref_z);
        N_VLinearCombination(terms, c.data(), our_terms.data(), our_z);
        INFO(terms << " terms, into the first " << into_first << ", c0 " << c0);
        CHECK(same(ref_z, our_z));
      }
    }
  }
}
