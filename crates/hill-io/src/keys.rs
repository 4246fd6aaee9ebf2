//! The keys of each section with a one-line description (symbol, unit), and spelling help.

/// The sections of a parameter file, in file order.
pub const SECTIONS: [&str; 3] = ["flexor", "extensor", "arm"];

/// Keys of `[flexor]` and `[extensor]` (`MuscleParams::NAMES` order) with their descriptions.
///
/// The deprecated spellings `v_CElimb_des`, `v_CElimb_asc` and `v_PEE`
/// (`MuscleParams::DEPRECATED_NAMES`) are still read, as the `nu_*` keys they name.
pub const MUSCLE_KEYS: [(&str, &str); 20] = [
    ("F_max", "F_max (N): maximum isometric force"),
    ("l_CEopt", "l_CE,opt (m): optimal CE length"),
    ("DeltaW_limb_des", "ΔW_des (1): width of the descending limb"),
    ("DeltaW_limb_asc", "ΔW_asc (1): width of the ascending limb"),
    ("nu_CElimb_des", "ν_CE,des (1): exponent of the descending limb"),
    ("nu_CElimb_asc", "ν_CE,asc (1): exponent of the ascending limb"),
    ("A_rel0", "A_rel,0 (1): Hill parameter A / F_max"),
    ("B_rel0", "B_rel,0 (1/s): Hill parameter B / l_CE,opt"),
    ("S_eccentric", "S_e (1): eccentric/concentric slope ratio at 0"),
    ("F_eccentric", "F_e (1): eccentric force asymptote / q F_isom F_max"),
    ("L_PEE0", "L_PEE,0 (1): PEE rest length / l_CE,opt"),
    ("nu_PEE", "ν_PEE (1): PEE exponent"),
    ("F_PEE", "F_PEE (1): PEE force at (1 + ΔW_des) l_CE,opt / F_max"),
    ("l_SEE0", "l_SEE,0 (m): SEE rest length"),
    ("DeltaU_SEEnll", "ΔU_SEE,nll (1): SEE strain at the non-linear/linear transition"),
    ("DeltaU_SEEl", "ΔU_SEE,l (1): SEE strain of the linear part per ΔF_SEE,0"),
    ("DeltaF_SEE0", "ΔF_SEE,0 (N): SEE force at the transition"),
    ("D_SE", "D_SE (1): SDE damping factor of d_SE,max"),
    ("R_SE", "R_SE (1): SDE damping at zero force / d_SE,max"),
    ("q_0", "q_0 (1): lowest activity"),
];

/// Keys of `[arm]` (names of docs/reference/arm-scenario.md#arm-field-names) with their
/// descriptions, in file order.
///
/// `flex_lmtc` and `ext_lmtc` are arrays of 3 numbers, `activation` and `geometry` are strings;
/// every other key is a number.
pub const ARM_KEYS: [(&str, &str); 22] = [
    ("I", "I (kg·m²): forearm and hand inertia about the elbow"),
    ("q_flex", "q_flex (1): flexor activity (stimulation u with dynamics)"),
    ("q_ext", "q_ext (1): extensor activity (stimulation u with dynamics)"),
    ("phi0_deg", "φ(0) (°): initial elbow angle"),
    ("phi_des_deg", "φ_des (°): target elbow angle"),
    ("reach_tol_deg", "(°): target reached at φ ≥ φ_des − reach_tol_deg"),
    ("t_end", "T (s): simulated time"),
    ("flex_lmtc", "(m): flexor l_MTC = c0 + c1 φ + c2 φ², φ in rad"),
    ("ext_lmtc", "(m): extensor l_MTC = c0 + c1 φ + c2 φ², φ in rad"),
    (
        "activation",
        "activation dynamics: \"none\", \"first-order\", \"hatze\", \"umberger\" or \"millard\"",
    ),
    ("tau_act", "τ (s): first-order activation time constant (millard: at a = 0)"),
    ("tau_deact", "τ_deact (s): millard deactivation time constant at a = 0"),
    ("hatze_m", "m (1/s): Hatze rate constant"),
    ("hatze_c", "c (mol/l): Hatze constant"),
    ("hatze_eta", "η (l/mol): Hatze constant"),
    ("hatze_k", "k (1): Hatze length-dependence constant"),
    ("hatze_q0", "q_0 (1): Hatze activity at zero calcium"),
    ("hatze_nu", "ν (1): Hatze exponent"),
    ("umberger_c1", "c₁ (1/s): Umberger/He activation, stimulation-dependent rate"),
    ("umberger_c2", "c₂ (1/s): Umberger/He activation, deactivation rate"),
    (
        "geometry",
        "l_MTC(φ): \"polynomials\" (flex_lmtc, ext_lmtc) or \"sites\" (docs/reference/site-elbow.md)",
    ),
    ("a_e", "a_e (m): extensor origin behind the hinge (geometry = \"sites\")"),
];

/// Keys of `[energy]` of a driven-muscle file (`hill drive --params`), with descriptions:
/// the variant, the values its defaults are built from, then single-value overrides.
pub const ENERGY_KEYS: [(&str, &str); 12] = [
    ("model", "energy model: \"haeufle2020\" (default) or \"umberger2003\""),
    ("FT", "FT (1): fast-twitch fibre fraction, default 0.45"),
    ("rho", "ρ (kg/m³): muscle density, default 1059.7"),
    ("tension", "(N/m²): F_max / PCSA, default 0.25e6; mass = ρ F_max / tension · l_CEopt"),
    ("v_max_ST", "(l_CEopt/s): slow-twitch maximal velocity (umberger2003), default 4.8"),
    ("h_AM", "h_AM (W/kg): activation-maintenance heat rate (override)"),
    ("S", "S (1): heat scaling, 1.0 anaerobic or 1.5 aerobic (override)"),
    ("alpha_ST", "α_ST (W/kg per l_CEopt/s): slow-twitch shortening heat (override)"),
    ("alpha_FT", "α_FT (W/kg per l_CEopt/s): fast-twitch shortening heat (override)"),
    ("alpha_L", "α_L (W/kg per l_CEopt/s): lengthening heat (override)"),
    ("f_FT", "f_FT (1): fast-twitch weight of the shortening heat (override)"),
    ("mass", "m (kg): muscle mass (override)"),
];

/// Return `names` as an English list of alternatives, each between `quote`s:
/// `"a", "b" or "c"`.
///
/// ```
/// assert_eq!(hill_io::alternatives(["none", "hatze"], "\""), "\"none\" or \"hatze\"");
/// ```
pub fn alternatives<'a>(names: impl IntoIterator<Item = &'a str>, quote: &str) -> String {
    let quoted: Vec<String> = names.into_iter().map(|n| format!("{quote}{n}{quote}")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// Return the valid keys of `section` (one of [`SECTIONS`], `muscle` or `energy`).
pub(crate) fn keys_of(section: &str) -> impl Iterator<Item = &'static str> {
    let table: &'static [(&str, &str)] = match section {
        "arm" => &ARM_KEYS,
        "energy" => &ENERGY_KEYS,
        _ => &MUSCLE_KEYS,
    };
    table.iter().map(|(k, _)| *k)
}

/// Return the candidate closest to `word` by edit distance (ignoring case), if it is close
/// enough to be a plausible misspelling: for "did you mean …?" messages.
///
/// ```
/// assert_eq!(hill_io::closest("F_mx", ["F_max", "l_CEopt"]), Some("F_max"));
/// assert_eq!(hill_io::closest("banana", ["F_max", "l_CEopt"]), None);
/// ```
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 2).max(2);
    candidates
        .into_iter()
        .map(|c| (edit_distance(&word.to_lowercase(), &c.to_lowercase()), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// Levenshtein distance between `a` and `b` (in chars).
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use hill_core::{ArmParams, MuscleParams};

    #[test]
    fn muscle_keys_are_the_core_names_in_order() {
        let keys: Vec<_> = MUSCLE_KEYS.iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, MuscleParams::NAMES);
    }

    #[test]
    fn arm_keys_are_the_core_keys_in_order() {
        let keys: Vec<_> = ARM_KEYS.iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, ArmParams::KEYS);
    }

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions() {
        assert_eq!(edit_distance("F_mx", "F_max"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }

    #[test]
    fn closest_suggests_near_misses_only() {
        assert_eq!(closest("F_mx", keys_of("flexor")), Some("F_max"));
        assert_eq!(closest("l_ceopt", keys_of("flexor")), Some("l_CEopt"));
        assert_eq!(closest("flexr", SECTIONS), Some("flexor"));
        assert_eq!(closest("completely_unrelated", keys_of("arm")), None);
    }
}
