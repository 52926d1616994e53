//! The hydraulic circuit on its own (MODEL.md §7): gas relations, energy identity, flow laws,
//! steady state under a prescribed ram motion, and input validation.

use wec_time::hydraulic::{
    Accumulators, GasProperties, HydraulicConfig, HydraulicError, MachineLaw, R_NITROGEN,
};

fn chapter() -> HydraulicConfig {
    HydraulicConfig::chapter_3_7_5()
}

#[test]
fn state_at_hits_the_requested_pressure_difference_and_temperatures() {
    let acc = chapter().accumulators;
    for &(dp, t1, t2) in &[
        (111.8e5, 300.0, 300.0),
        (50e5, 280.0, 320.0),
        (0.0, 300.0, 300.0),
    ] {
        let s = acc.state_at(dp, t1, t2).unwrap();
        let charge = acc.charge_for(&s);
        let (p1, p2) = acc.pressures(&charge, s.vol1);
        assert!((p1 - s.p1).abs() <= 1e-9 * s.p1);
        assert!((p2 - s.p2).abs() <= 1e-9 * s.p1);
        assert!((p1 - p2 - dp).abs() <= 1e-9 * s.p1, "{p1} {p2} {dp}");
        let (tt1, tt2) = acc.temperatures(&charge, s.vol1);
        assert!((tt1 - t1).abs() < 1e-9 * t1 && (tt2 - t2).abs() < 1e-9 * t2);
        assert!((s.vol1 + s.vol2 - acc.v0).abs() < 1e-12);
        // Ideal gas: V_i = m_i R T_i / p_i.
        assert!((s.vol1 - acc.m1 * R_NITROGEN * t1 / s.p1).abs() < 1e-9 * s.vol1);
    }
}

/// The chapter's V0 = 5.17 m³ with Δp = 111.8 bar at 300 K puts the pressures at ≈ 118 and
/// 6.6 bar, not the 127.4 / 15.6 bar of §3.7.5: the chapter's pressures at 300 K need only
/// 2.76 m³ of gas (docs/validation.md discusses the discrepancy).
#[test]
fn chapter_pressures_imply_a_smaller_gas_volume_at_300_k() {
    let acc = chapter().accumulators;
    let s = acc.state_at(111.8e5, 300.0, 300.0).unwrap();
    assert!((s.p1 / 1e5 - 118.41).abs() < 0.05, "{}", s.p1 / 1e5);
    assert!((s.p2 / 1e5 - 6.61).abs() < 0.05, "{}", s.p2 / 1e5);
    let v_needed = R_NITROGEN * 300.0 * (150.0 / 127.4e5 + 30.0 / 15.6e5);
    assert!((v_needed - 2.7607).abs() < 1e-3, "{v_needed}");
}

#[test]
fn stored_energy_derivative_is_the_pressure_difference() {
    // dU/dV1 = −(p1 − p2) for isentropic gas: the work balance dU/dt = (p1 − p2)(q − q_m).
    let acc = chapter().accumulators;
    let s = acc.state_at(100e5, 300.0, 300.0).unwrap();
    let c = acc.charge_for(&s);
    let h = 1e-6;
    let du = (acc.stored_energy(&c, s.vol1 + h) - acc.stored_energy(&c, s.vol1 - h)) / (2.0 * h);
    let (p1, p2) = acc.pressures(&c, s.vol1);
    assert!(
        (du + (p1 - p2)).abs() < 1e-6 * (p1 - p2),
        "{du} vs {}",
        p1 - p2
    );
    // Stiffness by finite differences.
    let k = acc.pressure_stiffness(&c, s.vol1);
    let dp = |v: f64| {
        let (a, b) = acc.pressures(&c, v);
        a - b
    };
    let k_fd = (dp(s.vol1 + h) - dp(s.vol1 - h)) / (2.0 * h);
    assert!((k - k_fd).abs() < 1e-6 * k.abs(), "{k} {k_fd}");
}

#[test]
fn machine_laws() {
    let sc = 0.01767;
    let g = 0.6e-6;
    let dp = 100e5;
    let ctrl = MachineLaw::Controlled { g };
    assert!((ctrl.flow(sc, dp) - g * sc * sc * dp).abs() < 1e-18);
    // P_m = Δp q_m = G Sc² Δp² (3.96–3.97).
    assert!((dp * ctrl.flow(sc, dp) - g * sc * sc * dp * dp).abs() < 1e-6);
    // Pelton from a nozzle: q = A_n sqrt(2 η Δp / ρ_w) (Bernoulli, 3.89).
    let pel = MachineLaw::pelton_from_nozzle(1e-4, 0.9, 1000.0).unwrap();
    let q = pel.flow(sc, dp);
    assert!(
        (q - 1e-4 * (2.0 * 0.9 * dp / 1000.0).sqrt()).abs() < 1e-12,
        "{q}"
    );
    let motor = MachineLaw::Motor {
        displacement: 1e-5,
        speed: 150.0,
    };
    assert!((motor.flow(sc, dp) - 1.5e-3).abs() < 1e-15);
    for law in [ctrl, pel, motor] {
        assert_eq!(law.flow(sc, 0.0), 0.0);
        assert_eq!(law.flow(sc, -1e5), 0.0);
    }
}

/// Under a prescribed sinusoidal ram motion ξ' = U sin ωt the circuit settles where the mean
/// machine flow equals the mean ram flow, `G Sc² Δp̄ = Sc · 2U/π`, and the work balance
/// `∫ (p1 − p2) q dt = ∫ P_m dt + ΔU` holds to the integration error.
#[test]
fn prescribed_motion_settles_to_the_flow_balance() {
    let cfg = chapter();
    let acc = cfg.accumulators;
    let sc = cfg.ram_area;
    let g = cfg.machine.control_g().unwrap();
    let (u, w) = (0.5, 2.0 * std::f64::consts::PI / 9.0);
    let dp_expected = sc * 2.0 * u / std::f64::consts::PI / (g * sc * sc);
    // Start away from the balance (80 % of Δp) at 300 K.
    let s0 = acc.state_at(0.8 * dp_expected, 300.0, 300.0).unwrap();
    let charge = acc.charge_for(&s0);
    let f = |t: f64, v1: f64| cfg.dvol1_dt(&charge, v1, u * (w * t).sin());
    let power = |t: f64, v1: f64| {
        let (p1, p2) = acc.pressures(&charge, v1);
        (
            (p1 - p2) * sc * (u * (w * t).sin()).abs(),
            cfg.machine_power(&charge, v1),
        )
    };
    let dt = 0.01;
    let period: f64 = 9.0;
    let n_per = (period / dt).round() as usize;
    let mut v1 = s0.vol1;
    let mut t = 0.0;
    let (mut e_in, mut e_m) = (0.0, 0.0);
    let u0 = acc.stored_energy(&charge, v1);
    let mut dp_last_period = 0.0;
    let periods = 400;
    for per in 0..periods {
        for _ in 0..n_per {
            // RK4 on V1; Simpson on the powers (same nodes).
            let k1 = f(t, v1);
            let k2 = f(t + 0.5 * dt, v1 + 0.5 * dt * k1);
            let k3 = f(t + 0.5 * dt, v1 + 0.5 * dt * k2);
            let k4 = f(t + dt, v1 + dt * k3);
            let (a0, m0) = power(t, v1);
            let (a1, m1) = power(t + 0.5 * dt, v1 + 0.25 * dt * (k1 + k2));
            let v_next = v1 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            let (a2, m2) = power(t + dt, v_next);
            e_in += dt / 6.0 * (a0 + 4.0 * a1 + a2);
            e_m += dt / 6.0 * (m0 + 4.0 * m1 + m2);
            v1 = v_next;
            t += dt;
            if per == periods - 1 {
                let (p1, p2) = acc.pressures(&charge, v1);
                dp_last_period += (p1 - p2) / n_per as f64;
            }
        }
    }
    let rel = (dp_last_period - dp_expected).abs() / dp_expected;
    assert!(
        rel < 2e-3,
        "Δp̄ = {dp_last_period}, expected {dp_expected}, rel {rel}"
    );
    let du = acc.stored_energy(&charge, v1) - u0;
    let bal = (e_in - e_m - du) / e_in;
    assert!(bal.abs() < 1e-6, "energy balance residual {bal}");
}

fn field_of(e: &HydraulicError) -> String {
    match e {
        HydraulicError::OutOfRange { field, .. } => field.clone(),
        HydraulicError::GasVolumeTooSmall { .. } => "gas-volume".into(),
        other => format!("{other:?}"),
    }
}

#[test]
fn bad_input_names_the_field_value_and_range() {
    let cases: Vec<(Result<HydraulicConfig, HydraulicError>, &str)> = vec![
        (
            HydraulicConfig::new(0.01767, -150.0, 30.0, 5.17, 0.6e-6),
            "gas-mass-hp",
        ),
        (
            HydraulicConfig::new(0.01767, 150.0, -30.0, 5.17, 0.6e-6),
            "gas-mass-lp",
        ),
        (
            HydraulicConfig::new(0.01767, 150.0, 30.0, -5.17, 0.6e-6),
            "gas-volume",
        ),
        (
            HydraulicConfig::new(-0.01767, 150.0, 30.0, 5.17, 0.6e-6),
            "ram-area",
        ),
        (
            HydraulicConfig::new(0.01767, 150.0, 30.0, 5.17, 0.0),
            "control-g",
        ),
        (
            HydraulicConfig::new(0.01767, 150.0, 30.0, 5.17, -1e-6),
            "control-g",
        ),
        (
            HydraulicConfig::new(0.01767, 150.0, 30.0, 5.17, f64::NAN),
            "control-g",
        ),
        (chapter().with_latching(0.5), "latching-r"),
        (chapter().with_losses(-1.0, 0.0), "loss-k"),
        (chapter().with_losses(0.0, -1.0), "fluid-inertia"),
        (chapter().with_gas_temperature(-3.0), "gas-temperature"),
        // 180 kg of nitrogen at 300 K and ≤ 1000 bar needs more than 0.16 m³.
        (
            HydraulicConfig::new(0.01767, 150.0, 30.0, 0.1, 0.6e-6),
            "gas-volume",
        ),
        (
            chapter().with_gas(GasProperties {
                gamma: 0.9,
                gas_constant: R_NITROGEN,
            }),
            "gas-gamma",
        ),
    ];
    for (r, field) in cases {
        let e = r.expect_err(field);
        assert_eq!(field_of(&e), field, "{e}");
        let msg = e.to_string();
        assert!(msg.contains(field), "message should name {field}: {msg}");
    }
    let e = HydraulicConfig::new(0.01767, 150.0, 30.0, 0.1, 0.6e-6).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("0.1") && msg.contains("m³") && msg.contains("0.16"),
        "{msg}"
    );
    assert!(Accumulators::new(150.0, 30.0, 0.0, GasProperties::default()).is_err());
    assert!(MachineLaw::pelton_from_nozzle(1e-4, 1.5, 1000.0).is_err());
}
