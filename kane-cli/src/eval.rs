//! The JSON contract of `kane-eval`: named inputs in, named outputs out, strict checking.

use kane_runtime::{EvalError, Model, Output};
use serde_json::{Map, Value, json};

/// One evaluation point, in model order.
#[derive(Clone, Debug)]
pub struct Case {
    /// Time.
    pub t: f64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Speeds (dependent ones filled from the constraints when omitted).
    pub u: Vec<f64>,
    /// Parameters (optional ones not given are 0 and are read by no reported output).
    pub p: Vec<f64>,
    /// Inputs (likewise).
    pub w: Vec<f64>,
}

fn indices_needed(model: &dyn Model, kind: &str, fill_dependent: bool) -> Vec<usize> {
    let mut outs = vec![Output::QDot, Output::UDot];
    if model.has_constraint_forces() {
        outs.push(Output::ConstraintForces);
    }
    if fill_dependent {
        outs.push(Output::ResidualVelocity);
    }
    let mut v: Vec<usize> = outs
        .into_iter()
        .flat_map(|o| {
            let u = model.uses(o);
            if kind == "params" { u.parameters.to_vec() } else { u.inputs.to_vec() }
        })
        .collect();
    v.sort();
    v.dedup();
    v
}

fn named(
    obj: Option<&Value>,
    names: &[&str],
    required: &[usize],
    section: &str,
) -> Result<(Vec<f64>, Vec<bool>), String> {
    let empty = Map::new();
    let map = match obj {
        None => &empty,
        Some(Value::Object(m)) => m,
        Some(v) => return Err(format!("`{section}` must be an object of name: number, got {v}")),
    };
    for k in map.keys() {
        if !names.contains(&k.as_str()) {
            return Err(format!("unknown name `{k}` in `{section}`; expected: {}", names.join(", ")));
        }
    }
    let mut vals = vec![0.0; names.len()];
    let mut given = vec![false; names.len()];
    for (i, n) in names.iter().enumerate() {
        match map.get(*n) {
            Some(v) => {
                vals[i] = number(v, &format!("`{section}.{n}`"))?;
                given[i] = true;
            }
            None if required.contains(&i) => return Err(format!("missing `{section}.{n}`")),
            None => {}
        }
    }
    Ok((vals, given))
}

/// Parse the `{"cases": [...]}` document for `model`.
pub fn parse_cases(model: &dyn Model, doc: &Value) -> Result<Vec<Case>, String> {
    let obj = doc.as_object().ok_or("the input must be a JSON object with a `cases` array")?;
    for k in obj.keys() {
        if k != "cases" {
            return Err(format!("unknown top-level key `{k}` (expected only `cases`)"));
        }
    }
    let cases = obj.get("cases").and_then(|c| c.as_array()).ok_or("`cases` must be an array")?;
    cases
        .iter()
        .enumerate()
        .map(|(ci, c)| {
            let co = c.as_object().ok_or_else(|| format!("case {ci}: each case must be an object"))?;
            parse_state(model, co, "t", &[]).map_err(|e| format!("case {ci}: {e}"))
        })
        .collect()
}

/// Parse one state object: `t_key` (time, default 0), `q`, `u`, `params`, `inputs`, plus any
/// `extra` keys the caller reads itself. Unknown keys and names, missing required names and
/// non-numbers are errors that name the problem. Dependent speeds omitted from `u` are computed
/// from the constraints.
pub fn parse_state(model: &dyn Model, co: &Map<String, Value>, t_key: &str, extra: &[&str]) -> Result<Case, String> {
    for k in co.keys() {
        if !(k == t_key || ["q", "u", "params", "inputs"].contains(&k.as_str()) || extra.contains(&k.as_str())) {
            return Err(format!(
                "unknown key `{k}` (expected {t_key}, q, u, params, inputs{})",
                extra.iter().map(|e| format!(", {e}")).collect::<String>()
            ));
        }
    }
    let t = match co.get(t_key) {
        Some(v) => number(v, &format!("`{t_key}`"))?,
        None => 0.0,
    };
    let all_q: Vec<usize> = (0..model.nq()).collect();
    let independent: Vec<usize> = (0..model.n_independent()).collect();
    let (q, _) = named(co.get("q"), model.coordinates(), &all_q, "q")?;
    let (mut u, u_given) = named(co.get("u"), model.speeds(), &independent, "u")?;
    let fill = u_given.iter().any(|g| !g);
    let (p, _) = named(co.get("params"), model.parameters(), &indices_needed(model, "params", fill), "params")?;
    let (w, _) = named(co.get("inputs"), model.inputs(), &indices_needed(model, "inputs", fill), "inputs")?;
    if fill {
        // The residual u_D - A u_I - B is u_D with unit coefficient: at u_D = 0 it is -(A u_I + B).
        let p_ind = model.n_independent();
        let mut trial = u.clone();
        trial[p_ind..].iter_mut().for_each(|x| *x = 0.0);
        let mut r = vec![0.0; model.nu() - p_ind];
        model.residual_velocity(t, &q, &trial, &p, &w, &mut r).map_err(|e| e.to_string())?;
        for (k, g) in u_given[p_ind..].iter().enumerate() {
            if !g {
                u[p_ind + k] = -r[k];
            }
        }
    }
    Ok(Case { t, q, u, p, w })
}

/// A finite number from a JSON value, or an error naming `what`.
pub fn number(v: &Value, what: &str) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(format!("{what} is {x}, not a finite number")),
        None => Err(format!("{what} must be a number, got {v}")),
    }
}

fn obj(names: &[&str], vals: &[f64]) -> Value {
    Value::Object(names.iter().zip(vals).map(|(n, v)| (n.to_string(), json!(v))).collect())
}

/// Evaluate one case: `q'`, `u'` and (when generated) the constraint forces, by name.
pub fn evaluate(model: &dyn Model, c: &Case) -> Result<Value, EvalError> {
    let (nq, nu) = (model.nq(), model.nu());
    let mut qd = vec![0.0; nq];
    let mut ud = vec![0.0; nu];
    model.q_dot(c.t, &c.q, &c.u, &c.p, &c.w, &mut qd)?;
    model.u_dot(c.t, &c.q, &c.u, &c.p, &c.w, &mut ud)?;
    let mut out = Map::new();
    out.insert("q_dot".into(), obj(model.coordinates(), &qd));
    out.insert("u_dot".into(), obj(model.speeds(), &ud));
    if model.has_constraint_forces() {
        let mut fc = vec![0.0; nu];
        model.constraint_forces(c.t, &c.q, &c.u, &ud, &c.p, &c.w, &mut fc)?;
        out.insert("constraint_forces".into(), obj(model.speeds(), &fc));
    }
    Ok(Value::Object(out))
}

/// `--describe`: the names a model expects and returns.
pub fn describe(model: &dyn Model) -> Value {
    let names = |v: &[usize], all: &'static [&'static str]| v.iter().map(|&i| all[i]).collect::<Vec<_>>();
    let req_p = indices_needed(model, "params", false);
    let req_w = indices_needed(model, "inputs", false);
    let opt = |req: &[usize], all: &'static [&'static str]| {
        (0..all.len()).filter(|i| !req.contains(i)).map(|i| all[i]).collect::<Vec<_>>()
    };
    json!({
        "model": model.name(),
        "q": model.coordinates(),
        "u": model.speeds(),
        "u_independent": &model.speeds()[..model.n_independent()],
        "u_dependent": &model.speeds()[model.n_independent()..],
        "params": model.parameters(),
        "params_required": names(&req_p, model.parameters()),
        "params_optional": opt(&req_p, model.parameters()),
        "inputs": model.inputs(),
        "inputs_required": names(&req_w, model.inputs()),
        "inputs_optional": opt(&req_w, model.inputs()),
        "returns": {
            "q_dot": model.coordinates(),
            "u_dot": model.speeds(),
            "constraint_forces": if model.has_constraint_forces() { model.speeds() } else { &[] },
        },
        "notes": "t defaults to 0. Dependent speeds omitted from u are computed from the constraints (u_D = A u_I + B); optional params/inputs are read by none of the returned outputs.",
    })
}
