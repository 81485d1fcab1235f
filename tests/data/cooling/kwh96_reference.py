#!/usr/bin/env python3
"""Reference values of the KWH96 primordial (H + He) rate set in collisional ionisation equilibrium.

Katz, Weinberg & Hernquist 1996, ApJS 105, 19 (astro-ph/9509107): Table 2 (recombination and
collisional-ionisation coefficients, from Cen 1992 and Black 1981), eqs. (33)-(38) (the ionisation
balance; here without an ionising background, so that n_e cancels), Table 1 (cooling rates) with
eq. (23) (the free-free Gaunt factor). The formulas are re-implemented here independently of the
multizoom sources, from two public codes that implement this rate set:

  [G4] GADGET-4 (V. Springel et al.), src/cooling_sfr/cooling.cc, public mirror
       github.com/weiguangcui/Gadget4 at 226f62e5858c7ec3662a73bc96cc9d3e42be0f9b (2024-03-26):
       MakeRateTable() lines 486-539 (the Table 2 coefficients, the excitation rates and the
       free-free Gaunt factor with log10 T), find_abundances_and_rates() lines 305-324 (KWH eqs.
       33-38), CoolingRate() lines 421-437 (Table 1 written as ionisation energy x rate).
  [CH] Cholla (Schneider & Robertson), src/cooling/cooling_cuda.cu, primordial_cool(),
       github.com/cholla-hydro/cholla at 8478c9ede8a5e2cb72d6481a50023666d489a763 (2024-02-02):
       lines 217-224 (Table 2), 258-263 (CIE abundances), 267-278 (Table 1 coefficients as
       published).

Where they differ, the choice made here is:
  * Gaunt factor g_ff = 1.1 + 0.34 exp(-(5.5 - log10 T)^2 / 3): log10 as in [G4] (line 511, and
    its T > 1e9 K branch, line 465) and KWH96 eq. (23) (Spitzer 1978); [CH] line 277 writes the
    natural log, log(T), which is a transcription slip in [CH] (g_ff would peak at T = e^5.5 =
    245 K instead of 10^5.5 K), not followed.
  * Table 1 cooling coefficients as published, i.e. as written in [CH] (7.50e-19, 5.54e-17,
    1.27e-21, 9.38e-22, 4.95e-22, 8.70e-27, 1.55e-26, 3.48e-26, 1.24e-13, 1.42e-27). [G4]
    instead multiplies the Table 2 rates by energies (2.18e-11, 3.94e-11, 8.72e-11 erg;
    1.036e-16 T = 0.75 k T; 6.526e-11 erg) and uses 1.43e-27 for free-free below 1e9 K (line 511;
    1.42e-27 above, line 465). Those products are the published coefficients to their rounding
    (ratios 0.99970 ... 1.00705). Their total is written as the extra column lambda_g4.
  * Table 2: [G4] and [CH] agree (alpha_He++ = 4 alpha_H+ = 3.36e-10 s(T)). [G4] zeroes a rate
    whose exponent exceeds 70, which never happens for T >= 1e4 K (largest: 631515 / 1e4 = 63.2).
  * Abundances: eqs. (33)-(38) with no photo-ionisation. n_H+ / n_H is written as
    Gamma_H0 / (alpha_H+ + Gamma_H0), which equals eq. (34)'s 1 - n_H0 / n_H without its
    cancellation where hydrogen is nearly neutral.
  * No Compton term (no radiation background), as in [CH]; [G4] adds it only in comoving runs.

Output: log10 T = 4.00, 4.25, ..., 8.00, hydrogen mass fraction X = 0.76, y = n_He / n_H =
(1 - X) / (4 X), 10 significant digits, cgs. Regenerate with
    python3 tests/data/cooling/kwh96_reference.py > tests/data/cooling/kwh96_reference.txt
Needs Python 3 and numpy only.
"""

import sys

import numpy as np

X = 0.76
Y_HE = (1.0 - X) / (4.0 * X)

COLUMNS = [
    ("log10T", "log10 of the temperature [K] (exact multiples of 0.25)"),
    ("T", "temperature [K] = 10^log10T (for reading; recompute it from log10T)"),
    ("alpha_hp", "H+ radiative recombination [cm^3/s]"),
    ("alpha_hep", "He+ radiative recombination [cm^3/s]"),
    ("alpha_d", "He+ dielectronic recombination [cm^3/s]"),
    ("alpha_hepp", "He++ radiative recombination [cm^3/s]"),
    ("gamma_h0", "H0 collisional ionisation [cm^3/s]"),
    ("gamma_he0", "He0 collisional ionisation [cm^3/s]"),
    ("gamma_hep", "He+ collisional ionisation [cm^3/s]"),
    ("n_h0", "n_H0 / n_H in CIE"),
    ("n_hp", "n_H+ / n_H"),
    ("n_he0", "n_He0 / n_H"),
    ("n_hep", "n_He+ / n_H"),
    ("n_hepp", "n_He++ / n_H"),
    ("n_e", "n_e / n_H = n_H+ + n_He+ + 2 n_He++"),
    ("lambda", "Lambda / n_H^2 [erg cm^3/s], KWH96 Table 1 coefficients as published"),
    ("lambda_g4", "Lambda / n_H^2 [erg cm^3/s] in GADGET-4's form (energy x rate, 1.43e-27 ff)"),
]


def cen_correction(t):
    """Cen (1992)'s high-temperature factor 1 / (1 + (T / 1e5)^(1/2)) of the collisional rates."""
    return 1.0 / (1.0 + np.sqrt(t / 1.0e5))


def hydrogenic_shape(t):
    """T^(-1/2) (T / 1e3)^(-0.2) / (1 + (T / 1e6)^0.7), shared by the H+ and He++ recombinations."""
    return (t / 1.0e3) ** -0.2 / np.sqrt(t) / (1.0 + (t / 1.0e6) ** 0.7)


def table2(t):
    """KWH96 Table 2: recombination (alpha) and collisional-ionisation (Gamma_e) rates [cm^3/s]."""
    c = cen_correction(t)
    alpha_hp = 8.4e-11 * hydrogenic_shape(t)
    return {
        "alpha_hp": alpha_hp,
        "alpha_hep": 1.5e-10 * t ** -0.6353,
        "alpha_d": 1.9e-3 * t ** -1.5 * np.exp(-470000.0 / t) * (1.0 + 0.3 * np.exp(-94000.0 / t)),
        "alpha_hepp": 4.0 * alpha_hp,
        "gamma_h0": 5.85e-11 * np.sqrt(t) * np.exp(-157809.1 / t) * c,
        "gamma_he0": 2.38e-11 * np.sqrt(t) * np.exp(-285335.4 / t) * c,
        "gamma_hep": 5.68e-12 * np.sqrt(t) * np.exp(-631515.0 / t) * c,
    }


def cie(r, y):
    """KWH96 eqs. (33)-(38) without photo-ionisation: abundances per hydrogen nucleus."""
    n_h0 = r["alpha_hp"] / (r["alpha_hp"] + r["gamma_h0"])  # eq. (33)
    n_hp = r["gamma_h0"] / (r["alpha_hp"] + r["gamma_h0"])  # eq. (34) = 1 - n_H0, not cancelling
    down = (r["alpha_hep"] + r["alpha_d"]) / r["gamma_he0"]  # n_He0 / n_He+
    up = r["gamma_hep"] / r["alpha_hepp"]  # n_He++ / n_He+
    n_hep = y / (1.0 + down + up)  # eq. (35)
    n_he0 = n_hep * down  # eq. (36)
    n_hepp = n_hep * up  # eq. (37)
    n_e = n_hp + n_hep + 2.0 * n_hepp  # eq. (38)
    return {"n_h0": n_h0, "n_hp": n_hp, "n_he0": n_he0, "n_hep": n_hep, "n_hepp": n_hepp,
            "n_e": n_e}


def gaunt(t):
    """KWH96 eq. (23): the free-free Gaunt factor, with log10 T."""
    return 1.1 + 0.34 * np.exp(-((5.5 - np.log10(t)) ** 2) / 3.0)


def table1(t, a):
    """KWH96 Table 1 with its published coefficients: Lambda / n_H^2 [erg cm^3/s]."""
    c = cen_correction(t)
    s = np.sqrt(t)
    ne = a["n_e"]
    rec_shape = s * (t / 1.0e3) ** -0.2 / (1.0 + (t / 1.0e6) ** 0.7)
    excitation = (7.50e-19 * np.exp(-118348.0 / t) * c * a["n_h0"]
                  + 5.54e-17 * t ** -0.397 * np.exp(-473638.0 / t) * c * a["n_hep"])
    ionisation = (1.27e-21 * s * np.exp(-157809.1 / t) * c * a["n_h0"]
                  + 9.38e-22 * s * np.exp(-285335.4 / t) * c * a["n_he0"]
                  + 4.95e-22 * s * np.exp(-631515.0 / t) * c * a["n_hep"])
    recombination = (8.70e-27 * rec_shape * a["n_hp"]
                     + 1.55e-26 * t ** 0.3647 * a["n_hep"]
                     + 3.48e-26 * rec_shape * a["n_hepp"])
    dielectronic = (1.24e-13 * t ** -1.5 * np.exp(-470000.0 / t)
                    * (1.0 + 0.3 * np.exp(-94000.0 / t)) * a["n_hep"])
    free_free = 1.42e-27 * gaunt(t) * s * (a["n_hp"] + a["n_hep"] + 4.0 * a["n_hepp"])
    return ne * (excitation + ionisation + recombination + dielectronic + free_free)


def table1_gadget4_form(t, r, a):
    """The same processes written as GADGET-4 does: ionisation energies times the Table 2 rates,
    0.75 k T times the recombination rates, 6.526e-11 erg times alpha_d, free-free 1.43e-27."""
    c = cen_correction(t)
    ne = a["n_e"]
    excitation = (7.5e-19 * np.exp(-118348.0 / t) * c * a["n_h0"]
                  + 5.54e-17 * t ** -0.397 * np.exp(-473638.0 / t) * c * a["n_hep"])
    ionisation = (2.18e-11 * r["gamma_h0"] * a["n_h0"] + 3.94e-11 * r["gamma_he0"] * a["n_he0"]
                  + 8.72e-11 * r["gamma_hep"] * a["n_hep"])
    recombination = 1.036e-16 * t * (r["alpha_hp"] * a["n_hp"] + r["alpha_hep"] * a["n_hep"]
                                     + r["alpha_hepp"] * a["n_hepp"])
    dielectronic = 6.526e-11 * r["alpha_d"] * a["n_hep"]
    free_free = 1.43e-27 * np.sqrt(t) * gaunt(t) * (a["n_hp"] + a["n_hep"] + 4.0 * a["n_hepp"])
    return ne * (excitation + ionisation + recombination + dielectronic + free_free)


def main(out=sys.stdout):
    log_t = 4.0 + 0.25 * np.arange(17)  # exact binary fractions: 4.00, 4.25, ..., 8.00
    t = 10.0 ** log_t
    r = table2(t)
    a = cie(r, Y_HE)
    values = {"log10T": log_t, "T": t, **r, **a,
              "lambda": table1(t, a), "lambda_g4": table1_gadget4_form(t, r, a)}

    header = [
        "KWH96 primordial H+He rates, collisional ionisation equilibrium (no UV background)",
        "Katz, Weinberg & Hernquist 1996, ApJS 105, 19 (astro-ph/9509107): Table 2 rates",
        "(Cen 1992, Black 1981), eqs. (33)-(38) abundances, Table 1 cooling, eq. (23) g_ff.",
        "Formulas re-implemented independently (tests/data/cooling/kwh96_reference.py) from",
        "  GADGET-4 src/cooling_sfr/cooling.cc (github.com/weiguangcui/Gadget4 @ 226f62e5,",
        "    MakeRateTable lines 486-539, find_abundances_and_rates 305-324,",
        "    CoolingRate 421-437) and",
        "  Cholla src/cooling/cooling_cuda.cu primordial_cool (github.com/cholla-hydro/cholla",
        "    @ 8478c9ed, lines 217-278), with g_ff in log10 T as in GADGET-4 and KWH96 eq. (23)",
        "    (Cholla writes the natural log there); see the script's docstring.",
        "Generated by: python3 tests/data/cooling/kwh96_reference.py"
        " > tests/data/cooling/kwh96_reference.txt",
        f"numpy {np.__version__}, Python {sys.version.split()[0]}; 10 significant digits, cgs.",
        f"X = {X}  y = n_He / n_H = (1 - X) / (4 X) = {Y_HE:.9e}",
    ]
    for text in header:
        out.write(f"# {text}\n")
    out.write("# Columns:\n")
    for i, (name, meaning) in enumerate(COLUMNS, start=1):
        out.write(f"#  {i:2d} {name:<11s} {meaning}\n")
    out.write("# " + " ".join(name for name, _ in COLUMNS) + "\n")
    for i in range(len(log_t)):
        fields = [f"{log_t[i]:.2f}"] + [f"{values[name][i]:.9e}" for name, _ in COLUMNS[1:]]
        out.write(" ".join(fields) + "\n")


if __name__ == "__main__":
    main()
