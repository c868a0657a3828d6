//! The model's symbols: time, coordinates `q`, speeds `u`, parameters, inputs, prescribed
//! functions of time; and differentiation with respect to time along the motion.
//!
//! Every symbol lives in a Symbolica namespace named after the model, so the relative order of a
//! model's symbols (which Symbolica's canonical forms follow) depends only on that model, not on
//! what else the process derived before it.

use crate::error::{KaneError, Result};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::symbol;

/// What a symbol stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Time.
    Time,
    /// Generalized coordinate `q[i]`.
    Coordinate(usize),
    /// `q[i]'` (only inside speed definitions).
    CoordinateRate(usize),
    /// Generalized speed `u[i]` (declaration order).
    Speed(usize),
    /// `u[i]'`.
    SpeedRate(usize),
    /// Constant parameter.
    Parameter(usize),
    /// Specified input (a force component, or a prescribed function or its derivative).
    Input(usize),
    /// A named quantity for printed forms ([`System::define`](crate::System::define)).
    Definition(usize),
}

/// A function of time whose value and derivatives are inputs (`alpha(t)` of Example 2).
#[derive(Clone, Debug)]
pub(crate) struct Prescribed {
    /// Symbols for the value and each declared derivative, in order.
    pub(crate) orders: Vec<Symbol>,
}

/// The symbol table of one model.
#[derive(Clone, Debug)]
pub struct Symbols {
    namespace: String,
    pub(crate) time: Symbol,
    pub(crate) coordinates: Vec<(String, Symbol)>,
    pub(crate) coordinate_rates: Vec<Symbol>,
    pub(crate) speeds: Vec<(String, Symbol)>,
    pub(crate) speed_rates: Vec<Symbol>,
    pub(crate) parameters: Vec<(String, Symbol)>,
    pub(crate) inputs: Vec<(String, Symbol)>,
    /// Named quantities and their expressions ([`System::define`](crate::System::define)).
    pub(crate) definitions: Vec<(String, Symbol, Atom)>,
    pub(crate) prescribed: Vec<Prescribed>,
    roles: HashMap<Symbol, Role>,
    names: HashMap<String, Role>,
}

use crate::names::check_model_name;

impl Symbols {
    pub(crate) fn new(namespace: &str) -> Result<Self> {
        check_model_name(namespace)?;
        let time = symbol!(format!("{namespace}::t"));
        let mut s = Symbols {
            namespace: namespace.into(),
            time,
            coordinates: vec![],
            coordinate_rates: vec![],
            speeds: vec![],
            speed_rates: vec![],
            parameters: vec![],
            inputs: vec![],
            definitions: vec![],
            prescribed: vec![],
            roles: HashMap::new(),
            names: HashMap::new(),
        };
        s.roles.insert(time, Role::Time);
        s.names.insert("t".into(), Role::Time);
        Ok(s)
    }

    fn declare(&mut self, name: &str, role: Role, what: &'static str) -> Result<Symbol> {
        if !kane_codegen::is_valid_name(name) {
            return Err(KaneError::BadName { name: name.into(), what });
        }
        if name == "t" {
            return Err(KaneError::ReservedName { name: name.into(), meaning: "the model's time" });
        }
        if self.names.contains_key(name) {
            return Err(KaneError::DuplicateName { name: name.into() });
        }
        let sym = symbol!(format!("{}::{name}", self.namespace));
        self.names.insert(name.into(), role);
        self.roles.insert(sym, role);
        Ok(sym)
    }

    fn internal(&mut self, name: &str, role: Role) -> Symbol {
        // Internal names start with `__`, which no valid name does.
        let sym = symbol!(format!("{}::{name}", self.namespace));
        self.roles.insert(sym, role);
        sym
    }

    /// A symbol standing for an intermediate result (`__A_0_1`): never a user name.
    pub(crate) fn intermediate(&self, name: &str) -> Symbol {
        symbol!(format!("{}::__{name}", self.namespace))
    }

    pub(crate) fn add_coordinate(&mut self, name: &str) -> Result<Symbol> {
        let i = self.coordinates.len();
        let s = self.declare(name, Role::Coordinate(i), "coordinate")?;
        let rate = self.internal(&format!("__dot_{name}"), Role::CoordinateRate(i));
        self.coordinates.push((name.into(), s));
        self.coordinate_rates.push(rate);
        Ok(s)
    }

    pub(crate) fn add_speed(&mut self, name: &str) -> Result<Symbol> {
        let i = self.speeds.len();
        let s = self.declare(name, Role::Speed(i), "speed")?;
        let rate = self.internal(&format!("__dot_{name}"), Role::SpeedRate(i));
        self.speeds.push((name.into(), s));
        self.speed_rates.push(rate);
        Ok(s)
    }

    pub(crate) fn add_parameter(&mut self, name: &str) -> Result<Symbol> {
        let i = self.parameters.len();
        let s = self.declare(name, Role::Parameter(i), "parameter")?;
        self.parameters.push((name.into(), s));
        Ok(s)
    }

    pub(crate) fn add_input(&mut self, name: &str) -> Result<Symbol> {
        let i = self.inputs.len();
        let s = self.declare(name, Role::Input(i), "input")?;
        self.inputs.push((name.into(), s));
        Ok(s)
    }

    /// A prescribed function with `derivatives` derivatives; inputs named `name`, `name_dot`,
    /// `name_ddot`, then `name_d3`, ...
    pub(crate) fn add_definition(&mut self, name: &str, expr: Atom) -> Result<()> {
        let i = self.definitions.len();
        let s = self.declare(name, Role::Definition(i), "definition")?;
        self.definitions.push((name.into(), s, expr));
        Ok(())
    }

    pub(crate) fn add_prescribed(&mut self, name: &str, derivatives: usize) -> Result<Symbol> {
        let mut orders = Vec::new();
        for k in 0..=derivatives {
            let n = match k {
                0 => name.to_string(),
                1 => format!("{name}_dot"),
                2 => format!("{name}_ddot"),
                k => format!("{name}_d{k}"),
            };
            orders.push(self.add_input(&n)?);
        }
        let first = orders[0];
        self.prescribed.push(Prescribed { orders });
        Ok(first)
    }

    /// A symbol of the model by name (coordinates, speeds, parameters, inputs, `t`).
    pub fn atom(&self, name: &str) -> Option<Atom> {
        if name == "t" {
            return Some(Atom::var(self.time));
        }
        self.coordinates
            .iter()
            .chain(&self.speeds)
            .chain(&self.parameters)
            .chain(&self.inputs)
            .find(|(n, _)| n == name)
            .map(|(_, x)| Atom::var(*x))
    }

    /// The role of a symbol, if the model knows it.
    pub fn role(&self, s: Symbol) -> Option<Role> {
        self.roles.get(&s).copied()
    }

    /// The user-facing name of a symbol.
    pub fn name(&self, s: Symbol) -> String {
        s.get_stripped_name().to_string()
    }

    /// Check that `expr` only uses symbols of this model (and Symbolica's built-ins).
    pub(crate) fn check_known(&self, expr: &Atom, context: &str) -> Result<()> {
        let mut unknown: Vec<String> = expr
            .get_all_symbols(false)
            .into_iter()
            .filter(|s| !s.is_builtin() && !self.roles.contains_key(s))
            .map(|s| s.get_name().to_string())
            .collect();
        unknown.sort();
        match unknown.into_iter().next() {
            Some(symbol) => Err(KaneError::UnknownSymbol { symbol, context: context.into() }),
            None => Ok(()),
        }
    }

    /// Whether `expr` changes along a motion: it contains time, a coordinate or a speed.
    pub(crate) fn varies(&self, expr: &Atom) -> bool {
        expr.contains_symbol(self.time)
            || self.coordinates.iter().any(|(_, q)| expr.contains_symbol(*q))
            || self.has_speed(expr)
    }

    /// Whether `expr` contains any generalized speed.
    pub(crate) fn has_speed(&self, expr: &Atom) -> bool {
        self.speeds.iter().any(|(_, s)| expr.contains_symbol(*s))
    }

    /// The time derivative of `expr` along the motion: `q'` replaced by `q_dot` (the solved
    /// kinematic equations), `u'` kept as the acceleration symbols when `with_accelerations`,
    /// prescribed functions differentiated into their next derivative.
    pub(crate) fn dt(&self, expr: &Atom, q_dot: &[Atom], with_accelerations: bool) -> Result<Atom> {
        // Chain rule: one (partial derivative, rate) pair per symbol that `expr` holds; the
        // products and the sum are formed in one workspace batch.
        let mut pairs: Vec<(Atom, Atom)> = Vec::new();
        if expr.contains_symbol(self.time) {
            pairs.push((expr.derivative(self.time), Atom::num(1)));
        }
        for ((_, q), qd) in self.coordinates.iter().zip(q_dot) {
            if expr.contains_symbol(*q) {
                pairs.push((expr.derivative(*q), qd.clone()));
            }
        }
        if with_accelerations {
            for ((_, u), ud) in self.speeds.iter().zip(&self.speed_rates) {
                if expr.contains_symbol(*u) {
                    pairs.push((expr.derivative(*u), Atom::var(*ud)));
                }
            }
        }
        for p in &self.prescribed {
            for (k, s) in p.orders.iter().enumerate() {
                if expr.contains_symbol(*s) {
                    let next = p
                        .orders
                        .get(k + 1)
                        .ok_or_else(|| KaneError::MissingDerivative { input: self.name(p.orders[0]), order: k + 1 })?;
                    pairs.push((expr.derivative(*s), Atom::var(*next)));
                }
            }
        }
        Ok(crate::arith::batch(|ar| pairs.iter().fold(Atom::num(0), |acc, (d, rate)| ar.add(&acc, &ar.mul(d, rate)))))
    }
}
