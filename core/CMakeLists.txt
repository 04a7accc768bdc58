# slosh_core: the physics. No HTTP, no JSON, no files.
add_library(slosh_core
  src/accelerogram.cpp
  src/params.cpp
  src/result.cpp
  src/sph/state.cpp
  src/sph/neighbours.cpp
  src/sph/walls.cpp
  src/sph/pair_forces.cpp
  src/sph/rates.cpp
  src/sph/integrator.cpp
  src/sph/ab4_crank_nicolson.cpp
  src/sph/ab4_update.cpp
  src/sph/symplectic.cpp
  src/sph/symplectic_update.cpp
  src/sph/records.cpp
  src/free_surface.cpp
  src/wall_loads.cpp
  src/wall_profile.cpp
  src/run.cpp
  src/ensemble.cpp
  src/quality.cpp
  src/linear_model.cpp
  src/potential/sigma_laplace.cpp
  src/potential/potential_model.cpp
  src/code_check.cpp
  src/series.cpp
)
target_include_directories(slosh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(slosh_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The pair loop is built for the x86-64 baseline and, on x86-64, again for AVX2 and AVX-512,
# chosen at run time (slosh/core/isa.hpp). No FMA and no reassociation: every path gives the
# same results. (AVX-512F includes FMA for clang, so -mno-fma would switch it off there; its
# file relies on -ffp-contract=off alone, and scripts/pair_loop_mix.sh counts any FMA.)
# -fno-math-errno lets sqrt be one instruction (it changes no value); the vector helpers are
# internal and inlined, so the ABI note of -Wpsabi does not apply.
set_source_files_properties(src/sph/pair_forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
# the wall-pressure meter's profile loop, built like the pair loop (the same values: no FMA, no
# reassociation)
set_source_files_properties(src/wall_profile.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ftree-vectorize;$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>;-ffp-contract=off")
# the AB4 and symplectic updates likewise, on internal, inlined vectors of two, four and eight
# doubles
set_source_files_properties(src/sph/ab4_update.cpp src/sph/symplectic_update.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(slosh_core PRIVATE src/sph/pair_forces_avx2.cpp)
  set_source_files_properties(src/sph/pair_forces_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off;-fno-math-errno;-Wno-psabi;-O2;-funroll-loops")
  target_sources(slosh_core PRIVATE src/sph/pair_forces_avx512.cpp)
  set_source_files_properties(src/sph/pair_forces_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off;-fno-math-errno;-Wno-psabi;-O2;-funroll-loops")
  target_sources(slosh_core PRIVATE src/sph/ab4_update_avx2.cpp src/sph/ab4_update_avx512.cpp)
  target_sources(slosh_core PRIVATE src/sph/symplectic_update_avx2.cpp src/sph/symplectic_update_avx512.cpp)
  target_sources(slosh_core PRIVATE src/sph/records_avx512.cpp)
  target_sources(slosh_core PRIVATE src/wall_profile_avx2.cpp src/wall_profile_avx512.cpp)
  set_source_files_properties(src/wall_profile_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off;-fno-math-errno;-ftree-vectorize;$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
  set_source_files_properties(src/wall_profile_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mprefer-vector-width=512;-ffp-contract=off;-fno-math-errno;-ftree-vectorize;$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
  set_source_files_properties(src/sph/ab4_update_avx2.cpp src/sph/symplectic_update_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off;-Wno-psabi")
  set_source_files_properties(src/sph/ab4_update_avx512.cpp src/sph/symplectic_update_avx512.cpp
                              src/sph/records_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off;-Wno-psabi")
  target_compile_definitions(slosh_core PRIVATE SLOSH_HAVE_AVX2=1 SLOSH_HAVE_AVX512=1)
endif()
target_link_libraries(slosh_core PUBLIC Eigen3::Eigen Threads::Threads)
slosh_warnings(slosh_core)
