//! Model files kane does not trust: text from them never becomes code.
//!
//! A URDF file (or any string a user's model takes from elsewhere: a title, a frame's name, the
//! command line in the banner) reaches the generated module in comments, docs and string
//! literals. Each test here feeds text built to escape those places (line breaks, a `*/`,
//! quotes and backslashes, the "Trojan Source" bidirectional controls, keywords as joint
//! names) through an importer, and checks the emitted module with `syn`, not with kane's own
//! scanner: it parses into exactly the items a harmless model of the same shape gets, its
//! frame names read back from the `FRAMES` literal as the file wrote them, and no raw control
//! or bidirectional character is left in the file. One module is compiled with
//! `rustc -D warnings` as well.

use kane_sym::generate::{Derived, Options, derive};
use kane_sym::prelude::*;
use kane_sym::urdf::Import;
use std::collections::BTreeSet;

/// A two-link arm (revolute then prismatic, a fixed tool) with the given robot, link and
/// joint names, already escaped for XML.
fn arm(robot: &str, links: [&str; 4], joints: [&str; 3]) -> String {
    let link = |name: &str, mass: &str| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="0.1 0 0.05"/><mass value="{mass}"/>
               <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>"#
        )
    };
    let joint = |name: &str, kind: &str, parent: &str, child: &str, axis: &str| {
        format!(
            r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
               <origin xyz="0 0 0.3" rpy="0 0.5 0"/><axis xyz="{axis}"/>
               <limit effort="1" velocity="1" lower="-1" upper="1"/></joint>"#
        )
    };
    format!(
        r#"<?xml version="1.0"?><robot name="{robot}">{}{}{}{}{}{}{}</robot>"#,
        link(links[0], "1.0"),
        link(links[1], "0.7"),
        link(links[2], "0.4"),
        link(links[3], "0.1"),
        joint(joints[0], "revolute", links[0], links[1], "0 0 1"),
        joint(joints[1], "prismatic", links[1], links[2], "1 0 0"),
        joint(joints[2], "fixed", links[2], links[3], "1 0 0"),
    )
}

/// The hostile names: as XML text, and as the parser hands them over.
const ROBOT: &str = "arm&#10;pub fn injected() {}&#10;// */ /*&#x202E;";
const LINKS: [&str; 4] = [
    "base&#13;&quot;q&quot;\\",
    "up&#x2066;per&#10;fn x() {}",
    "tool */ pub fn y() {} /*",
    "tip&#x2028;&#x200B;&#xFEFF;",
];
const LINKS_READ: [&str; 4] =
    ["base\r\"q\"\\", "up\u{2066}per\nfn x() {}", "tool */ pub fn y() {} /*", "tip\u{2028}\u{200b}\u{feff}"];
const JOINTS: [&str; 3] = ["type", "j&#10;fn z() {}", "self"];
const COMMAND: &str = "kane-derive --urdf /tmp/a\n#[no_mangle] pub fn w() {}\n\u{202e}.urdf";

fn harmless() -> String {
    arm("arm", ["base", "upper", "tool", "tip"], ["shoulder", "slide", "weld"])
}

fn hostile() -> String {
    arm(ROBOT, LINKS, JOINTS)
}

fn options() -> Options {
    let mut o = Options { joint_space: kane_sym::JointSpace::all(), ..Options::default() };
    o.codegen.math(MathBackend::Std).command(COMMAND);
    o
}

/// The items of a module as kind and name, in order.
fn items(source: &str) -> Vec<String> {
    let file = syn::parse_file(source).unwrap_or_else(|e| panic!("the module does not parse: {e}\n{source}"));
    file.items
        .iter()
        .map(|item| match item {
            syn::Item::Fn(f) => format!("fn {}", f.sig.ident),
            syn::Item::Const(c) => format!("const {}", c.ident),
            syn::Item::Struct(s) => format!("struct {}", s.ident),
            syn::Item::Enum(e) => format!("enum {}", e.ident),
            syn::Item::Impl(_) => "impl".to_string(),
            syn::Item::Use(_) => "use".to_string(),
            other => format!("other item: {}", quote_kind(other)),
        })
        .collect()
}

fn quote_kind(item: &syn::Item) -> &'static str {
    match item {
        syn::Item::Mod(_) => "mod",
        syn::Item::Static(_) => "static",
        syn::Item::Macro(_) => "macro",
        _ => "something else",
    }
}

/// The strings of the `FRAMES` constant, read by `syn` (so escapes are undone).
fn frames(source: &str) -> Vec<String> {
    let file = syn::parse_file(source).unwrap();
    let item = file.items.iter().find_map(|i| match i {
        syn::Item::Const(c) if c.ident == "FRAMES" => Some(c),
        _ => None,
    });
    let syn::Expr::Array(array) = item.expect("a FRAMES constant").expr.as_ref() else { panic!("FRAMES is an array") };
    array
        .elems
        .iter()
        .map(|e| match e {
            syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => s.value(),
            other => panic!("not a string literal: {other:?}"),
        })
        .collect()
}

/// Control characters but the line feed, and the bidirectional and invisible format
/// characters: written out here, independently of kane's own list.
fn raw_hazards(source: &str) -> BTreeSet<u32> {
    source
        .chars()
        .filter(|&c| {
            (c.is_control() && c != '\n')
                || matches!(c as u32, 0x061c | 0x200b..=0x200f | 0x2028..=0x202e | 0x2060 | 0x2066..=0x2069 | 0xfeff)
        })
        .map(|c| c as u32)
        .collect()
}

fn check(harmless: &Derived, hostile: &Derived, options: &Options) -> String {
    let (a, b) = (harmless.emit(&options.codegen).unwrap().source, hostile.emit(&options.codegen).unwrap().source);
    assert_eq!(items(&b), items(&a), "the hostile names changed the module's items");
    assert!(!items(&b).iter().any(|i| ["fn injected", "fn x", "fn y", "fn z", "fn w"].contains(&i.as_str())));
    assert_eq!(raw_hazards(&b), BTreeSet::new(), "raw control or bidirectional characters in the module");
    let mut want = vec![LINKS_READ[0].to_string()];
    want.extend(LINKS_READ[1..].iter().map(|s| s.to_string()));
    assert_eq!(frames(&b), want, "the frame names do not read back as the file wrote them");
    b
}

#[test]
fn urdf_names_stay_text_in_the_dense_form() {
    let options = options();
    let a = derive(&Import::new().text("arm.urdf", &harmless()).unwrap(), &options).unwrap();
    let b = derive(&Import::new().text("arm.urdf", &hostile()).unwrap(), &options).unwrap();
    check(&a, &b, &options);
}

#[test]
fn urdf_names_stay_text_in_the_recursive_form_and_the_module_compiles() {
    let options = options();
    let a = Import::new().derive_text("arm.urdf", &harmless(), &options).unwrap();
    let b = Import::new().derive_text("arm.urdf", &hostile(), &options).unwrap();
    let source = check(&a, &b, &options);
    let dir = std::env::temp_dir().join(format!("kane-untrusted-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let lib = dir.join("hostile.rs");
    std::fs::write(&lib, &source).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = std::process::Command::new(rustc)
        .args(["--edition", "2024", "--crate-type", "lib", "-D", "warnings", "--emit", "metadata", "-o"])
        .arg(dir.join("libhostile.rmeta"))
        .arg(&lib)
        .output()
        .expect("rustc runs");
    assert!(out.status.success(), "the hostile module does not compile:\n{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A user's own `System` whose title and frame names come from elsewhere.
fn pendulum(title: &str, frame: &str) -> kane_sym::Result<System> {
    let mut s = System::new("pendulum")?;
    s.set_title(title);
    let q = s.coordinate("q")?;
    let u = s.speed("u")?;
    s.kinematic(&q, u)?;
    let [m, l, g] = ["m", "l", "g"].map(|n| s.parameter(n).unwrap());
    let n = s.inertial_frame();
    let b = s.orient_axis("B", n, Axis::Z, &q)?;
    let p = s.point_at("P", s.origin(), Vector::unit(b, Axis::X) * &l)?;
    s.particle("bob", p, m.clone())?;
    s.force(p, Vector::unit(n, Axis::Y) * &(-(&m * &g)))?;
    let tau = s.input("tau")?;
    s.torque(b, Vector::unit(n, Axis::Z) * &tau)?;
    s.kinematic_frame(frame, b, p)?;
    Ok(s)
}

#[test]
fn a_systems_title_and_frame_names_stay_text() {
    let options = options();
    let a = derive(&pendulum("pendulum", "bob").unwrap(), &options).unwrap();
    let title = "pendulum\n*/ pub fn injected() {}\r\u{202e}";
    let b = derive(&pendulum(title, LINKS_READ[1]).unwrap(), &options).unwrap();
    let (sa, sb) = (a.emit(&options.codegen).unwrap().source, b.emit(&options.codegen).unwrap().source);
    assert_eq!(items(&sb), items(&sa));
    assert_eq!(raw_hazards(&sb), BTreeSet::new());
    assert_eq!(frames(&sb), [LINKS_READ[1]]);
    // The title is still there for a reader, escaped.
    assert!(sb.contains("pendulum\\u{a}*/ pub fn injected() {}\\u{d}\\u{202e}"), "{}", &sb[..400]);
}
