//! What a blob holds, validated (`modrc inspect`).

use std::fmt::Write as _;

use modrc_core::blob::{BlobError, BlobView};
use modrc_core::normalise::InputMap;
use modrc_core::WeightScheme;

/// A human-readable description of a blob, after full validation.
pub fn describe(bytes: &[u8]) -> Result<String, BlobError> {
    let v = BlobView::parse(bytes)?;
    let d = v.definition();
    let t = v.training();
    let mut s = String::new();
    let scheme = match d.scheme {
        WeightScheme::NormalF32 => "normal-f32 (N(0,1) weights, f32 products)",
        WeightScheme::UniformQ15 => "uniform-q15 (Q15 weights, Q15 states, exact integer products)",
    };
    let _ = writeln!(s, "module            {} ({:?})", v.kind(), v.kind());
    let _ = writeln!(s, "blob              {} bytes, format {}, CRC ok", bytes.len(), v.version());
    let _ = writeln!(s, "sizes             {} inputs, {} neurons, {} outputs", d.inputs, d.neurons, v.outputs());
    let _ = writeln!(s, "scheme            {scheme}");
    let _ = writeln!(s, "seed              {}", d.seed);
    let _ = writeln!(s, "spectral radius   {} (scale {} applied to the raw matrix)", d.spectral_radius, d.scale);
    let _ = writeln!(s, "connection frac.  {}", d.connection_fraction);
    let _ = writeln!(s, "input weights     0 w.p. {}, else ±{}", d.input_zero_probability, d.input_magnitude);
    let _ = writeln!(s, "bias              {} on a fraction {} of the neurons", d.bias_value, d.bias_fraction);
    let _ = writeln!(s, "leak rate         {}", d.leak_rate);
    let floor: f32 = crate::dyn_esn::option_value(t.options, "deviation_floor")
        .and_then(|f| f.trim_end_matches("*span").parse().ok())
        .unwrap_or(0.05);
    let _ = writeln!(
        s,
        "normalisation     z = clamp((raw − μ) / σ, −{0}, {0}); σ ≥ {floor} × span (255 distances, 1 camera)",
        v.clip()
    );
    if let InputMap::NearBand { centre, width, mix } = v.input_map() {
        let _ = writeln!(
            s,
            "input map         raw ← {mix}·255·σ((raw − {centre}) / {width}) + {}·raw, before the normalisation",
            1.0 - mix
        );
    }
    let kinds = crate::train::channel_kinds(v.kind());
    let mut counts = [0usize; 3];
    for (c, (m, sd)) in v.mean().zip(v.deviation()).enumerate() {
        let (name, note) = match kinds.get(c) {
            Some(kind @ crate::train::ChannelKind::Distance) | Some(kind @ crate::train::ChannelKind::Camera) => {
                let slot = usize::from(*kind == crate::train::ChannelKind::Camera);
                counts[slot] += 1;
                let name = format!("{}{}", ["d", "c"][slot], counts[slot] - 1);
                let floored = (sd - floor * kind.span()).abs() <= 1e-6 * kind.span();
                (name, if floored { "  (floored: near-constant channel)" } else { "" })
            }
            Some(crate::train::ChannelKind::Unit) => {
                counts[2] += 1;
                (
                    ["oaL", "oaR", "gsL", "gsR"].get(counts[2] - 1).unwrap_or(&"unit").to_string(),
                    "  (speed / 300, identity)",
                )
            }
            None => (format!("#{c}"), ""),
        };
        let _ = writeln!(s, "  {name:<5}           μ = {m:10.4}  σ = {sd:10.4}{note}");
    }
    let _ = writeln!(s, "training          {} samples after a washout of {}", t.samples, t.washout);
    let _ = writeln!(s, "ridge             {:e} (chosen by free-run NRMSE on held-out data)", t.ridge);
    let _ = writeln!(
        s,
        "NRMSE             train {:.4}, validation {:.4}, free-run {:.4}",
        t.nrmse_train, t.nrmse_validation, t.nrmse_free_run
    );
    let w_u_zero = v.w_u().all(|w| w == 0.0);
    let _ = writeln!(
        s,
        "readout           W_u {}, |W_y| max {:.4}",
        if w_u_zero { "all zero" } else { "used" },
        v.w_y().map(f32::abs).fold(0.0, f32::max)
    );
    let _ = writeln!(s, "options");
    for kv in t.options.split_whitespace() {
        let _ = writeln!(s, "  {kv}");
    }
    if crate::dyn_esn::option_value(t.options, "degenerate") == Some("yes") {
        let _ = writeln!(s, "WARNING           the fit is degenerate: the targets are a linear function of the speed inputs; judge it in closed loop");
    }
    Ok(s)
}
