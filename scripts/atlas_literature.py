"""The atlas's insects and what the literature published about their hover stability.

Read by scripts/write_atlas.py. One entry per insect: its model files, and the published
studies of its dynamic stability with the reference, the aerodynamic model the study used, the
modes and the verdict it reports, and how much of that was checked for this repository.

"checked" says where the statement was verified: "summary" means the study's own summary
(abstract) was read for this atlas and states what is written here; "not re-checked" means the
statement is the study's widely quoted result, not verified against the paper here, and is to
be treated as unverified. Nothing here is a number the atlas compares digit by digit: the
studies use CFD (Navier-Stokes) or other quasi-steady models, so agreement is about the mode
structure and the verdict.

The longitudinal modes of the Sun group's studies, in their words: an unstable oscillatory mode
(pitching and horizontal motion), a stable fast subsidence mode (pitching and horizontal
motion) and a stable slow subsidence mode (mainly vertical motion).
"""

SUN_THREE_MODES = ("one unstable oscillatory mode (pitch and horizontal motion), one stable "
                   "fast subsidence (pitch and horizontal motion), one stable slow subsidence "
                   "(mainly vertical)")

# The Sun group's survey of several hovering insects, quoted for each of them alike.
SUN_WANG_XIONG_2007 = {
    "reference": "Sun, Wang and Xiong 2007, Dynamic flight stability of hovering insects, "
                 "Acta Mech. Sin. 23, 231-246",
    "aerodynamics": "CFD (Navier-Stokes) stability derivatives, rigid body with "
                    "wingbeat-averaged forces",
    "modes": SUN_THREE_MODES,
    "verdict": "unstable",
    "checked": "not re-checked",
}

INSECTS = [
    {
        "name": "hawkmoth",
        "species": "Hawkmoth, Manduca sexta",
        "published": [
            {"reference": "Hassan and Taha, Multi-Body Formulation of Flapping Wing Dynamics, "
                          "Part II (the paper this project follows), Section IV",
             "aerodynamics": "quasi-steady blade element (C_La from the extended lifting line), "
                             "flap angles as states, geometric-control averaging",
             "modes": "first order: one unstable real root (141.5 1/s); second order: every "
                      "eigenvalue in the left half-plane",
             "verdict": "unstable at first order, stable at second order",
             "checked": "the paper (docs/FLOQUET.md, docs/AVERAGING_HIGHER_ORDER.md)"},
            {"reference": "Gao, Aono and Liu 2009, A numerical analysis of dynamic flight "
                          "stability of hawkmoth hovering, J. Biomech. Sci. Eng. 4 (1)",
             "aerodynamics": "CFD (Navier-Stokes) stability derivatives, rigid body with "
                             "wingbeat-averaged forces",
             "modes": "one stable oscillatory mode, one stable fast subsidence, one stable "
                      "slow subsidence (longitudinal)",
             "verdict": "stable",
             "checked": "summary"},
            {"reference": "Wu and Sun 2012, Floquet stability analysis of the longitudinal "
                          "dynamics of two hovering model insects, J. R. Soc. Interface "
                          "(doi 10.1098/rsif.2012.0072)",
             "aerodynamics": "equations of motion coupled with Navier-Stokes simulation; "
                             "Floquet (cyclic-motion) and averaged (fixed-point) analyses",
             "modes": "mode list not checked here",
             "verdict": "Floquet theory agrees with the simulation; the averaged model does "
                        "not, because the body oscillates strongly at the wingbeat frequency",
             "checked": "summary"},
        ],
    },
    {
        "name": "bumblebee",
        "species": "Bumblebee, Bombus terrestris",
        "published": [
            {"reference": "Sun and Xiong 2005, Dynamic flight stability of a hovering "
                          "bumblebee, J. Exp. Biol. 208, 447-459",
             "aerodynamics": "CFD (Navier-Stokes) stability derivatives, rigid body with "
                             "wingbeat-averaged forces",
             "modes": SUN_THREE_MODES + "; the oscillation (negligible vertical motion) has "
                      "a period of 0.32 s and doubles in 0.1 s, i.e. lambda = 6.9 +- 19.6i 1/s; "
                      "the fast subsidence halves in 0.024 s (-28.9 1/s), the slow one in 0.37 s "
                      "(-1.87 1/s); wingbeat period 6.4 ms (lambda = ln 2 / time, omega = "
                      "2 pi / period, converted here)",
             "verdict": "unstable",
             "checked": "summary"},
        ],
    },
    {
        "name": "drosophila",
        "species": "Fruit fly, Drosophila melanogaster",
        "published": [
            {"reference": "Chang and Wang 2014, Predicting fruit fly's sensing rate with "
                          "insect flight simulations, PNAS 111, 11246-11251",
             "aerodynamics": "free-flight simulation of a model fly (the aerodynamic model is "
                             "not stated in the summary)",
             "modes": "not listed in the summary; the flight is dynamically unstable and is "
                      "stabilized by feedback on the body pitch",
             "verdict": "unstable without feedback",
             "checked": "summary"},
            {"reference": "Whitehead et al. 2015, Pitch perfect: how fruit flies control their "
                          "body pitch angle, J. Exp. Biol. 218 (21), 3508",
             "aerodynamics": "experiment (free flight, impulsive pitch perturbations) and "
                             "numerical simulation",
             "modes": "not listed in the summary; pitch deflections are corrected actively "
                      "in 29 +- 8 ms",
             "verdict": "aerodynamically unstable in pitch, stabilized by a PI reflex",
             "checked": "summary"},
        ],
    },
    {
        "name": "hoverfly",
        "species": "Hoverfly, Episyrphus balteatus",
        "published": [
            {"reference": "Sun and Wang 2007, Flight stabilization control of a hovering "
                          "model insect, J. Exp. Biol. 210, 2714-2722 (hoverfly data)",
             "aerodynamics": "CFD (Navier-Stokes) stability and control derivatives, rigid "
                             "body with wingbeat-averaged forces",
             "modes": SUN_THREE_MODES,
             "verdict": "unstable (but controllable)",
             "checked": "summary"},
            SUN_WANG_XIONG_2007,
        ],
    },
    {
        "name": "dronefly",
        "species": "Dronefly, Eristalis tenax",
        "published": [
            {"reference": "Wu and Sun 2012, Floquet stability analysis of the longitudinal "
                          "dynamics of two hovering model insects, J. R. Soc. Interface "
                          "(doi 10.1098/rsif.2012.0072)",
             "aerodynamics": "equations of motion coupled with Navier-Stokes simulation; "
                             "Floquet (cyclic-motion) and averaged (fixed-point) analyses",
             "modes": "mode list not checked here; very small body oscillation at the "
                      "wingbeat frequency (high frequency, small wing-mass ratio)",
             "verdict": "Floquet and averaged-model theory both agree with the simulation",
             "checked": "summary"},
            {"reference": "Zhang and Sun 2010, Dynamic flight stability of a hovering model "
                          "insect: lateral motion, Acta Mech. Sin. 26, 175-190",
             "aerodynamics": "CFD (Navier-Stokes) stability derivatives, rigid body with "
                             "wingbeat-averaged forces",
             "modes": "longitudinal: unstable, disturbances double in about 14 wingbeat periods "
                      "(lambda T = ln 2 / 14 = 0.050, converted here); lateral: an unstable slow "
                      "divergence (doubling in about 9 periods), a stable slow oscillatory mode "
                      "and a stable fast subsidence",
             "verdict": "unstable (longitudinal and lateral)",
             "checked": "summary"},
            SUN_WANG_XIONG_2007,
        ],
    },
]
