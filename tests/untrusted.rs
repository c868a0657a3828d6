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

/// The same arm with plain robot and link names, and the hostile file's joint names (they
/// become identifiers, `u_type`, by the name rule): so the two modules differ in text only.
fn harmless() -> String {
    arm("arm", ["base", "upper", "tool", "tip"], JOINTS)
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

/// The module's tokens with every doc attribute left out and every string literal emptied:
/// what a compiler sees of it but for the text kane may quote from its inputs. Comments are
/// not tokens, so text that stayed in one leaves no trace here; text that escaped a comment
/// or a literal (an item, an attribute, a statement) does.
fn code_tokens(source: &str) -> String {
    fn walk(tokens: proc_macro2::TokenStream, out: &mut Vec<String>) {
        let mut it = tokens.into_iter().peekable();
        while let Some(t) = it.next() {
            match t {
                proc_macro2::TokenTree::Punct(p) if p.as_char() == '#' => {
                    let doc = matches!(it.peek(), Some(proc_macro2::TokenTree::Group(g))
                        if g.stream().into_iter().next().is_some_and(|f| f.to_string() == "doc"));
                    if doc {
                        it.next();
                    } else {
                        out.push("#".into());
                    }
                }
                proc_macro2::TokenTree::Group(g) => {
                    out.push(format!("{:?}(", g.delimiter()));
                    walk(g.stream(), out);
                    // A trailing comma is layout (prettyplease adds one to a list it breaks).
                    if out.last().is_some_and(|t| t == ",") {
                        out.pop();
                    }
                    out.push(")".into());
                }
                proc_macro2::TokenTree::Literal(l) if l.to_string().starts_with('"') => out.push("\"\"".into()),
                other => out.push(other.to_string()),
            }
        }
    }
    let tokens: proc_macro2::TokenStream = source.parse().expect("the module lexes");
    let mut out = vec![];
    walk(tokens, &mut out);
    out.join(" ")
}

fn check(harmless: &Derived, hostile: &Derived, options: &Options) -> String {
    let (a, b) = (harmless.emit(&options.codegen).unwrap().source, hostile.emit(&options.codegen).unwrap().source);
    assert_eq!(items(&b), items(&a), "the hostile names changed the module's items");
    let (ta, tb) = (code_tokens(&a), code_tokens(&b));
    let first = ta.split(' ').zip(tb.split(' ')).position(|(x, y)| x != y);
    let around =
        |t: &str| first.map(|k| t.split(' ').skip(k.saturating_sub(12)).take(24).collect::<Vec<_>>().join(" "));
    assert!(
        ta == tb,
        "the hostile names changed the module's code, not only its text:\n{:?}\n{:?}",
        around(&ta),
        around(&tb)
    );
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
    assert!(code_tokens(&sb) == code_tokens(&sa), "the title or the frame's name changed the code");
    assert_eq!(raw_hazards(&sb), BTreeSet::new());
    assert_eq!(frames(&sb), [LINKS_READ[1]]);
    // The title is still there for a reader, escaped.
    assert!(sb.contains("pendulum\\u{a}*/ pub fn injected() {}\\u{d}\\u{202e}"), "{}", &sb[..400]);
}

/// A link with an inertial element (`mass`, centre `com`, inertia `ixx iyy izz ixy`), or
/// without one (`mass` empty).
fn link(name: &str, mass: &str, com: &str, inertia: [&str; 4]) -> String {
    if mass.is_empty() {
        return format!(r#"<link name="{name}"/>"#);
    }
    let [xx, yy, zz, xy] = inertia;
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{mass}"/>
           <inertia ixx="{xx}" ixy="{xy}" ixz="0" iyy="{yy}" iyz="0" izz="{zz}"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, xyz: &str, axis: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
           <origin xyz="{xyz}"/><axis xyz="{axis}"/></joint>"#
    )
}

fn robot(parts: &[String]) -> String {
    format!(r#"<robot name="r">{}</robot>"#, parts.concat())
}

const SOLID: [&str; 4] = ["0.01", "0.02", "0.015", "0"];

/// The error both forms give `xml`: the dense import (then its derivation) and the recursive
/// derivation must refuse it with the same message.
fn one_verdict(xml: &str, floating: bool, mimic: kane_sym::urdf::Mimic) -> String {
    let mut import = Import::new();
    import.floating_base(floating).mimic(mimic);
    let options = Options::default();
    let dense = import.text("r.urdf", xml).and_then(|s| derive(&s, &options)).map(|_| ());
    let recursive = import.derive_text("r.urdf", xml, &options).map(|_| ());
    let (dense, recursive) = match (dense, recursive) {
        (Err(d), Err(r)) => (d, r),
        (d, r) => panic!("one form accepted the robot: dense {d:?}, recursive {r:?}"),
    };
    assert_eq!(dense.to_string(), recursive.to_string(), "the two forms disagree");
    assert!(matches!(dense, kane_sym::KaneError::Urdf { .. }), "not named as the file's problem: {dense}");
    dense.to_string()
}

fn says(text: &str, words: &[&str]) {
    for w in words {
        assert!(text.contains(w), "`{text}` does not say `{w}`");
    }
}

#[test]
fn both_forms_refuse_degenerate_robots_with_one_named_error() {
    use kane_sym::urdf::Mimic;
    let base = link("base", "", "", SOLID);
    // The centre of mass on the hinge's axis and no inertia about it: nothing resists the turn.
    let on_axis = robot(&[
        base.clone(),
        link("bob", "1", "0 0 0.3", ["0", "0", "0", "0"]),
        joint("hinge", "revolute", "base", "bob", "0 0 0", "0 0 1"),
    ]);
    says(
        &one_verdict(&on_axis, false, Mimic::Refuse),
        &["joint `hinge`", "singular at every configuration", "u_hinge"],
    );
    // A massless link between two collinear hinges: only their sum moves mass.
    let collinear = robot(&[
        base.clone(),
        link("between", "", "", SOLID),
        link("arm", "2", "0.4 0 0", SOLID),
        joint("first", "revolute", "base", "between", "0 0 0", "0 0 1"),
        joint("second", "revolute", "between", "arm", "0 0 0", "0 0 1"),
    ]);
    says(&one_verdict(&collinear, false, Mimic::Refuse), &["singular at every configuration", "u_first - u_second"]);
    // A massless floating base with one arm on a hinge: the base turns the arm as the hinge does.
    let floating = robot(&[
        base.clone(),
        link("arm", "2", "0.4 0 0", SOLID),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0 0 1"),
    ]);
    says(&one_verdict(&floating, true, Mimic::Refuse), &["singular at every configuration", "base_wz", "u_hinge"]);
    // A mass that overflows what the generated code computes.
    let heavy = robot(&[
        base.clone(),
        link("arm", "1e308", "0.4 0 0", SOLID),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0 0 1"),
    ]);
    says(&one_verdict(&heavy, false, Mimic::Refuse), &["link `arm`", "overflows f64", "1e308"]);
    // So small that the generated solve's products underflow to zero.
    let light = robot(&[
        base.clone(),
        link("arm", "1e-170", "0.4 0 0", ["1e-172", "1e-172", "1e-172", "0"]),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0 0 1"),
    ]);
    says(&one_verdict(&light, false, Mimic::Refuse), &["joint `hinge`", "underflow"]);
    // Positive definite, but no body has principal moments 1, 1, 3.
    let impossible = robot(&[
        base.clone(),
        link("arm", "2", "0.4 0 0", ["1", "1", "3", "0"]),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0 0 1"),
    ]);
    says(&one_verdict(&impossible, false, Mimic::Refuse), &["link `arm`", "triangle inequality"]);
    // A mimic joint is refused unless the import says how to read it.
    let mimic = robot(&[
        base,
        link("left", "1", "0 0.1 0", SOLID),
        link("right", "1", "0 -0.1 0", SOLID),
        joint("a", "prismatic", "base", "left", "0 0 0", "0 1 0"),
        joint("b", "prismatic", "base", "right", "0 0 0", "0 -1 0")
            .replace("</joint>", r#"<mimic joint="a"/></joint>"#),
    ]);
    says(&one_verdict(&mimic, false, Mimic::Refuse), &["joint `b`", "mimics joint `a`", "Mimic::Independent"]);
    // With damping asked for, a nonzero Coulomb friction is refused rather than dropped.
    let rubbing = robot(&[
        link("base", "", "", SOLID),
        link("arm", "2", "0.4 0 0", SOLID),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0 0 1")
            .replace("</joint>", r#"<dynamics damping="0.1" friction="0.5"/></joint>"#),
    ]);
    let mut damped = Import::new();
    damped.damping(true);
    for error in
        [damped.check_text("r.urdf", &rubbing), damped.derive_text("r.urdf", &rubbing, &Options::default()).map(|_| ())]
    {
        says(&error.unwrap_err().to_string(), &["joint `hinge`", "friction", "not modelled"]);
    }
    assert!(Import::new().check_text("r.urdf", &rubbing).is_ok(), "without damping <dynamics> is not read");
    let mut independent = Import::new();
    independent.mimic(Mimic::Independent);
    assert!(independent.derive_text("r.urdf", &mimic, &Options::default()).is_ok());
    assert!(independent.text("r.urdf", &mimic).and_then(|s| derive(&s, &Options::default())).is_ok());
}

#[test]
fn a_thin_rod_on_the_triangle_s_edge_is_a_body() {
    // I = diag(0, m l²/12, m l²/12): I2 + I3 > I1 and I1 + I2 = I3 exactly, the triangle's edge.
    let rod = robot(&[
        link("base", "", "", SOLID),
        link("rod", "3", "0.5 0 0", ["0", "0.25", "0.25", "0"]),
        joint("hinge", "revolute", "base", "rod", "0 0 0", "0 1 0"),
    ]);
    assert!(Import::new().derive_text("r.urdf", &rod, &Options::default()).is_ok());
    assert!(Import::new().text("r.urdf", &rod).and_then(|s| derive(&s, &Options::default())).is_ok());
}

/// Every robot of a directory of URDF files (example-robot-data's, say) passes the verdict, or
/// is refused for a reason printed here. Run by hand: `KANE_ROBOTS_DIR=<dir> cargo test -p
/// kane-tests --test untrusted -- --ignored --nocapture` (BENCHMARKS.md, "Untrusted input",
/// has the last run).
#[test]
#[ignore = "needs KANE_ROBOTS_DIR, a directory of URDF files"]
fn a_directory_of_robots_passes_the_verdict() {
    let dir = std::env::var("KANE_ROBOTS_DIR").expect("set KANE_ROBOTS_DIR to a directory of URDF files");
    let mut files = vec![];
    let mut stack = vec![std::path::PathBuf::from(dir)];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().map(Result::unwrap) {
            let path = e.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "urdf") {
                files.push(path);
            }
        }
    }
    files.sort();
    assert!(!files.is_empty(), "no URDF files found");
    let mut refused = 0;
    for file in &files {
        for floating in [false, true] {
            let mut import = Import::new();
            import.floating_base(floating).mimic(kane_sym::urdf::Mimic::Independent);
            let t0 = std::time::Instant::now();
            let verdict = import.check_file(file);
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let name = file.file_name().unwrap().to_string_lossy();
            match verdict {
                Ok(()) => println!("ok      {name} floating={floating} {ms:.1} ms"),
                Err(e) => {
                    refused += 1;
                    println!("REFUSED {name} floating={floating} {ms:.1} ms: {e}");
                }
            }
        }
    }
    println!("{} files, {refused} refusals", files.len());
}

/// An axis written to `f64` precision (`0.7071067811865476 0 0.7071067811865475`, as exporters
/// write `(1, 0, 1) / √2`) has a squared length whose exact square root would need the factors
/// of a 40-digit integer: iCub's file hung the importer on that. Both forms now take such an
/// axis normalized in `f64` (its shortest decimals), and finish at once. The bound of 60 s is a
/// hang detector for work that takes milliseconds, not a speed target.
#[test]
fn an_axis_of_long_decimals_does_not_hang_either_form() {
    let xml = robot(&[
        link("base", "", "", SOLID),
        link("arm", "2", "0.4 0 0", SOLID),
        joint("hinge", "revolute", "base", "arm", "0 0 0", "0.7071067811865476 0 0.7071067811865475"),
    ]);
    let (send, receive) = std::sync::mpsc::channel();
    // Symbolica runs on this one thread only while the test waits for it.
    std::thread::spawn(move || {
        let dense = Import::new().text("r.urdf", &xml).and_then(|s| derive(&s, &Options::default())).map(|_| ());
        let recursive = Import::new().derive_text("r.urdf", &xml, &Options::default()).map(|_| ());
        send.send((dense, recursive)).unwrap();
    });
    let (dense, recursive) = receive.recv_timeout(std::time::Duration::from_secs(60)).expect("the import hangs");
    assert!(dense.is_ok() && recursive.is_ok(), "dense {dense:?}, recursive {recursive:?}");
}
