# Integration tests: Python scripts (Debian's numpy/h5py/yt via MULTIZOOM_PYTHON) that drive the
# multizoom executable end to end. Each script gets the executable, the test data folder and its own
# scratch folder (emptied first), then its own ARGS. Label `integration`; add `long` to any that takes
# over ~60 s, and `regression` to those whose limits were calibrated on this code's own output (they
# guard against change, not against an independent reference). Every script's docstring states what
# it checks and why its tolerances are what they are.

# OMP_WAIT_POLICY=passive: results do not depend on it, but with the default (spinning) policy a
# 2-thread run on cores that other jobs also use (ctest -j, a shared machine) runs 10x slower or worse.
set(MULTIZOOM_INTEGRATION_ENV
    "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}:${CMAKE_SOURCE_DIR}/analysis;OMP_WAIT_POLICY=passive")

# multizoom_integration_test(NAME [SCRIPT name] [ARGS ...] [LABELS ...] [TIMEOUT s]):
# runs test_<SCRIPT or NAME>.py as the ctest test integration.<NAME>.
function(multizoom_integration_test name)
  cmake_parse_arguments(T "" "SCRIPT;TIMEOUT" "ARGS;LABELS" ${ARGN})
  if(NOT T_SCRIPT)
    set(T_SCRIPT ${name})
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME integration.${name}
           COMMAND ${MULTIZOOM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${T_SCRIPT}.py
                   $<TARGET_FILE:multizoom> ${CMAKE_SOURCE_DIR}/tests/data
                   ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name} ${T_ARGS})
  set_tests_properties(integration.${name} PROPERTIES
                       LABELS "integration;${T_LABELS}"
                       TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "${MULTIZOOM_INTEGRATION_ENV}")
endfunction()

# Acceptance test: 5000 steps of N = 1024 by direct summation (~15-25 s on two cores), in the default
# (non-long) set, and the same problem with the tree solver (~15 s).
multizoom_integration_test(plummer_energy ARGS direct TIMEOUT 1500)
multizoom_integration_test(plummer_energy_tree SCRIPT plummer_energy ARGS tree TIMEOUT 1500)
multizoom_integration_test(restart)
multizoom_integration_test(bad_input)
multizoom_integration_test(gadget4_read TIMEOUT 900)
multizoom_integration_test(yt_open)
multizoom_integration_test(cli)
# The module seam: uniform_field and constant_heating against their analytic answers (~1 s).
multizoom_integration_test(modules)
# Cooling, phases, sticky collisions: energy budget, restart, Temperature, bad input (~3 s).
multizoom_integration_test(multiphase)
# The zoom carries the phases: Phase, Metallicity recorded; cold inflow enters cold, split 8 (~2 s).
multizoom_integration_test(zoom_phases)
multizoom_integration_test(hydro_energy)
multizoom_integration_test(ghost_piston TIMEOUT 900)
multizoom_integration_test(yt_sph)
multizoom_integration_test(riemann_reference)
multizoom_integration_test(profiles)
# `multizoom ic glass` (16^3 and 1000 particles, ~5 s), checked in numpy.
multizoom_integration_test(glass)
# Issue 4's acceptance test (Sod tube, 18432 particles, ~42 s on two shared cores) and the same at
# half the resolution (~13 s); test_sod.py's docstring gives the limits' reasons.
multizoom_integration_test(sod ARGS 0.0078125 0.125 0.001 25 0.02 0.04 0.02 TIMEOUT 1500)
# Convergence instead of calibrated limits (issue 14): the L1 errors at 1/128 below those at 1/64.
multizoom_integration_test(sod_convergence SCRIPT sod
                           ARGS converge 0.015625 0.25 0.002 12 0.0078125 0.125 0.001 25
                           TIMEOUT 1500)
multizoom_integration_test(cosmo_ics)
# Multi-level Zel'dovich ICs: three 32^3 levels, numpy checks (~20 s).
multizoom_integration_test(cosmo_multilevel)
# ic cosmo on a tiled 16^3 glass (2^3 tiles), P(k) against linear theory (~3 s).
multizoom_integration_test(cosmo_glass)
# ic cosmo with lpt: 2 against a numpy second-order term (~1 s).
multizoom_integration_test(cosmo_2lpt)
multizoom_integration_test(linear_growth TIMEOUT 900)
multizoom_integration_test(zeldovich_pancake TIMEOUT 900)
multizoom_integration_test(identity_zoom TIMEOUT 900)
# `multizoom zoom`: two levels of a 12^3 tilted pancake, split ICs, summary, resume (~15 s).
multizoom_integration_test(zoom_pipeline TIMEOUT 900)
# A zoom of a static medium: no leak at the faces (~15 s).
multizoom_integration_test(zoom_static LABELS regression TIMEOUT 900)
# Comoving SPH: adiabatic expansion of lattices (LCDM with dark matter, EdS), an EdS glass against
# its static counterpart, restart bit for bit (~50 s).
multizoom_integration_test(comoving_gas TIMEOUT 900)
# The Zel'dovich pancake with cold gas (comoving SPH), 73728 particles, 42 steps (~80 s on two
# loaded shared cores, nearly all tree gravity).
multizoom_integration_test(zeldovich_pancake_gas SCRIPT zeldovich_pancake ARGS gas TIMEOUT 900)
# The pancake zoom acceptance (examples/pancake, both cases at the paper's resolutions, 25^3 / 50^3
# and 32^3 / 64^3; 337 s on the two Zen 5 cores of 2026-12-17, 562 s on the earlier Zen 1).
multizoom_integration_test(pancake_zoom_acceptance SCRIPT pancake_zoom ARGS paper LABELS long TIMEOUT 7200)

# Issue 4 acceptance problems. The acceptance runs at full size are `long` (Sedov 40^3 to t = 0.05:
# ~2 min; Evrard 2e4 particles to t = 3: ~10-25 min on two shared Zen 1 cores, 82 s on Zen 5);
# the quick variants (a 24^3 Sedov lattice; an Evrard sphere of fewer particles to t = 0.8) run in
# the default set.
multizoom_integration_test(sedov ARGS quick LABELS regression TIMEOUT 900)
multizoom_integration_test(sedov_acceptance SCRIPT sedov ARGS acceptance LABELS long TIMEOUT 3600)
# Issue 14: the blast on a 40^3 glass with the paper's 25 neighbours and the default energy equation
# (~30 s, glass included).
multizoom_integration_test(sedov_glass SCRIPT sedov ARGS glass TIMEOUT 1800)
multizoom_integration_test(evrard ARGS quick LABELS regression TIMEOUT 900)
multizoom_integration_test(evrard_acceptance SCRIPT evrard ARGS acceptance LABELS long TIMEOUT 7200)
# Issue 14: faults lose nothing (disk full), non-finite states stop the run, energy drift warns,
# one run per output folder (~1 min).
multizoom_integration_test(faults TIMEOUT 900)
# Issue 14: the comoving twin of identity_zoom (16^3 dark matter, z = 45 to 4, ~50 s).
multizoom_integration_test(identity_zoom_comoving TIMEOUT 900)
