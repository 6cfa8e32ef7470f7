//! Fix styles against numbers from the real LAMMPS (22 Jul 2025). Each test builds a Sim the
//! way the deck under tests/decks/fixes/ does (box, atoms and groups set directly, other
//! commands through the engine) and compares with the lmp output quoted in the comment.

use dmp::api::CmdResult;
use dmp::engine::setup::settings;
use dmp::engine::system::atoms::NewAtom;
use dmp::engine::{NativeEngine, Sim};
use dmp::input::boundary::{CommandCtx, Engine};
use dmp::input::variables::Variables;
use dmp::output::Output;

struct H {
    ne: NativeEngine,
    vars: Variables,
    out: Output,
}

fn words(line: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut any = false;
    for c in line.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            ' ' if !quoted => {
                if any {
                    v.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            c => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        v.push(cur);
    }
    v
}

impl H {
    /// units/style/dimension/boundary, a box, atoms (type, x) and the `mass` lines.
    fn new(
        setup: &[&str],
        lo: [f64; 3],
        hi: [f64; 3],
        ntypes: usize,
        atoms: &[(usize, [f64; 3])],
    ) -> H {
        let mut h = H {
            ne: NativeEngine { sim: Sim::new() },
            vars: Variables::new(),
            out: Output::silent(),
        };
        for l in setup {
            h.cmd(l);
        }
        let s = &mut h.ne.sim;
        if !s.atom_style_set {
            settings::set_atom_style(s, &["sph".to_string()]).unwrap();
        }
        s.domain.set_initial_box(lo, hi, false).unwrap();
        s.atoms.set_ntypes(ntypes);
        for (k, (t, x)) in atoms.iter().enumerate() {
            let mut a = NewAtom::at(*t, *x);
            a.tag = k as i64 + 1;
            s.atoms.push(a);
        }
        s.atoms.map_user = true;
        h
    }
    fn sim(&mut self) -> &mut Sim {
        &mut self.ne.sim
    }
    fn try_cmd(&mut self, line: &str) -> CmdResult<bool> {
        let w = words(line);
        let mut ctx = CommandCtx {
            vars: &mut self.vars,
            out: &mut self.out,
            file: "test",
            line: 0,
            skiprun: false,
        };
        self.ne.command(&w[0], &w[1..], &mut ctx)
    }
    fn cmd(&mut self, line: &str) {
        match self.try_cmd(line) {
            Ok(true) => {}
            Ok(false) => panic!("not an engine command: {line}"),
            Err(e) => panic!("{line}: {e:?}"),
        }
    }
    /// A group holding the atoms with these tags.
    fn group(&mut self, name: &str, tags: &[i64]) {
        let s = self.sim();
        let g = s.groups.find_or_create(name).unwrap();
        for i in 0..s.atoms.nlocal {
            if tags.contains(&s.atoms.tag[i]) {
                s.atoms.mask[i] |= 1 << g;
            }
        }
    }
    fn var(&mut self, name: &str, formula: &str) {
        self.var_style(name, "equal", formula);
    }
    fn var_style(&mut self, name: &str, style: &str, formula: &str) {
        let args = vec![name.to_string(), style.to_string(), formula.to_string()];
        let sim: &mut Sim = &mut self.ne.sim;
        self.vars
            .define(
                &args,
                sim,
                &mut |s: &str, _: &mut Variables, _: &mut dyn dmp::api::EvalEnv| Ok(s.to_string()),
            )
            .unwrap();
    }
    fn atom(&mut self, tag: i64) -> usize {
        self.sim().atoms.local_of(tag).unwrap()
    }
    fn x(&mut self, tag: i64) -> [f64; 3] {
        let i = self.atom(tag);
        self.sim().atoms.x[i]
    }
    fn v(&mut self, tag: i64) -> [f64; 3] {
        let i = self.atom(tag);
        self.sim().atoms.v[i]
    }
    fn f(&mut self, tag: i64) -> [f64; 3] {
        let i = self.atom(tag);
        self.sim().atoms.f[i]
    }
    fn set_v(&mut self, tag: i64, v: [f64; 3]) {
        let i = self.atom(tag);
        self.sim().atoms.v[i] = v;
    }
    fn fix_scalar(&mut self, id: &str) -> f64 {
        let k = self.sim().find_fix(id).unwrap();
        self.sim()
            .with_fix(k, |f, s| f.scalar(s))
            .flatten()
            .unwrap()
    }
    fn fix_vector(&mut self, id: &str, i: usize) -> f64 {
        let k = self.sim().find_fix(id).unwrap();
        self.sim()
            .with_fix(k, |f, s| f.vector(s, i))
            .flatten()
            .unwrap()
    }
}

fn close(a: f64, b: f64, what: &str) {
    let tol = 1e-12 * (1.0 + b.abs());
    assert!((a - b).abs() <= tol, "{what}: dmp {a:.17e} vs lmp {b:.17e}");
}
fn close3(a: [f64; 3], b: [f64; 3], what: &str) {
    for d in 0..3 {
        close(a[d], b[d], &format!("{what}[{d}]"));
    }
}

/// tests/decks/fixes/in.order: enforce2d before addforce leaves f_z = 3; viscous; setforce
/// NULL then addforce; fix move linear with NVE in the NULL... components (2d, no pair).
#[test]
fn order_viscous_setforce_addforce_move() {
    let mut h = H::new(
        &[
            "dimension 2",
            "units si",
            "atom_style sph",
            "boundary f f p",
        ],
        [0.0, 0.0, -0.01],
        [1.0, 1.0, 0.01],
        2,
        &[(1, [0.5, 0.5, 0.0]), (2, [0.6, 0.5, 0.0])],
    );
    h.cmd("mass * 1.0");
    h.group("a", &[1]);
    h.group("b", &[2]);
    for l in [
        "fix e all enforce2d",
        "fix af a addforce 1.0 2.0 3.0",
        "fix vv a viscous 0.5",
        "fix sf b setforce 0.0 NULL 0.0",
        "fix af2 b addforce 5.0 6.0 0.0",
        "fix mv b move linear 1.0 0.0 0.0 units box",
        "fix 1 a nve",
    ] {
        h.cmd(l);
    }
    h.set_v(1, [0.2, 0.3, 0.0]);
    h.cmd("timestep 0.01");
    h.cmd("run 2");
    // A 0.504179775 0.50636953750000002 0.00044999999999999999 0.21794380625000004
    //   0.33688449062500003 0.014999999999999999 0.89326125000000001 1.836148125 3
    close3(
        h.x(1),
        [0.504179775, 0.50636953750000002, 0.00044999999999999999],
        "x1",
    );
    close3(
        h.v(1),
        [
            0.21794380625000004,
            0.33688449062500003,
            0.014999999999999999,
        ],
        "v1",
    );
    close3(h.f(1), [0.89326125000000001, 1.836148125, 3.0], "f1");
    // AF -1.5182688500000001 0 0 0
    close(h.fix_scalar("af"), -1.5182688500000001, "f_af");
    for i in 1..=3 {
        close(h.fix_vector("af", i), 0.0, "f_af[i]");
    }
    // B 0.62 0.5 1 0 5 6 0 0
    close3(h.x(2), [0.62, 0.5, 0.0], "x2");
    close3(h.v(2), [1.0, 0.0, 0.0], "v2");
    close3(h.f(2), [5.0, 6.0, 0.0], "f2");
    close(h.fix_vector("sf", 1), 0.0, "f_sf[1]");
    close(h.fix_vector("sf", 2), 0.0, "f_sf[2]");
    // vest: only fix sph writes it
    let i = h.atom(2);
    assert_eq!(h.sim().atoms.vest[i], [0.0; 3]);
}

/// tests/decks/fixes/in.spring: spring/self xy + fix_modify energy, gravity vector (normalised),
/// dt/reset choosing dt each step (lmp thermo with %.17g).
#[test]
fn spring_gravity_dt_reset() {
    let mut h = H::new(
        &["units si", "atom_style sph", "boundary f f f"],
        [0.0; 3],
        [10.0; 3],
        2,
        &[(1, [1.0, 1.0, 1.0]), (2, [5.0, 5.0, 5.0])],
    );
    h.cmd("mass 1 2");
    h.cmd("mass 2 3");
    h.group("a", &[1]);
    h.group("b", &[2]);
    h.cmd("fix ss a spring/self 2.0 xy");
    h.cmd("fix g b gravity 9.81 vector 1 1 0");
    h.cmd("fix 1 all nve");
    h.cmd("fix dr all dt/reset 1 NULL 0.1 0.05 units box");
    h.cmd("fix_modify ss energy yes");
    h.set_v(2, [1.0, -2.0, 0.5]);
    let i = h.atom(1);
    h.sim().atoms.x[i] = [1.5, 1.25, 1.125];
    h.cmd("run 0");
    // step 0: dt 0.021821789023599242, f_ss 0.3125, f_g -208.10152570320093
    close(h.sim().dt, 0.021821789023599242, "dt at setup");
    close(h.fix_scalar("ss"), 0.3125, "f_ss");
    close(h.fix_scalar("g"), -208.10152570320093, "f_g");
    let k = h.sim().find_fix("ss").unwrap();
    let e = h.sim().with_fix(k, |f, s| f.energy(s)).unwrap();
    close(e, 0.3125, "spring energy with fix_modify energy yes");
    close3(h.f(1), [-1.0, -0.5, 0.0], "spring force");
    h.cmd("run 3");
    // A 1.4988794271617303 1.2494397135808653 1.125 -0.03345407329114105 -0.016727036645570528
    //   -0.99775885432346056 -0.4988794271617305
    close3(
        h.x(1),
        [1.4988794271617303, 1.2494397135808653, 1.125],
        "x1",
    );
    let (v1, f1) = (h.v(1), h.f(1));
    close(v1[0], -0.03345407329114105, "vx1");
    close(v1[1], -0.016727036645570528, "vy1");
    close(f1[0], -0.99775885432346056, "fx1");
    close(f1[1], -0.4988794271617305, "fy1");
    // B 5.0825122799756706 4.8816294072654474 5.0334804787850373 1.4644892477626592
    //   -1.5355107522373408 0.5
    close3(
        h.x(2),
        [5.0825122799756706, 4.8816294072654474, 5.0334804787850373],
        "x2",
    );
    close3(h.v(2), [1.4644892477626592, -1.5355107522373408, 0.5], "v2");
    // T 0.022932212570089733 0.066960957570074378 3 0.31110085355652023 -207.35530874377429
    close(h.sim().dt, 0.022932212570089733, "dt");
    close(h.sim().time(), 0.066960957570074378, "time");
    close(h.fix_scalar("dr"), 3.0, "f_dr");
    close(h.fix_scalar("ss"), 0.31110085355652023, "f_ss");
    close(h.fix_scalar("g"), -207.35530874377429, "f_g");
}

/// tests/decks/fixes/in.move: rotate about (5,5) z axis period 4; wiggle x with NULL y
/// (NVE under addforce) across a periodic boundary.
#[test]
fn move_rotate_wiggle() {
    let mut h = H::new(
        &["units si", "atom_style sph", "boundary p p p"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[(1, [2.0, 3.0, 1.0]), (1, [9.5, 4.0, 5.0])],
    );
    h.cmd("mass 1 2");
    h.group("r", &[1]);
    h.group("w", &[2]);
    h.cmd("fix mr r move rotate 5 5 0 0 0 1 4.0 units box");
    h.cmd("fix mw w move wiggle 1.0 NULL 0.0 3.0 units box");
    h.cmd("fix af w addforce 0.0 1.0 0.0");
    h.cmd("timestep 0.1");
    h.cmd("run 7");
    // R 5.4200415491580953 1.4189994279558031 1 5.6250225448174476 0.65979972251877372 0
    close3(
        h.x(1),
        [5.4200415491580953, 1.4189994279558031, 1.0],
        "x rotate",
    );
    close3(
        h.v(1),
        [5.6250225448174476, 0.65979972251877372, 0.0],
        "v rotate",
    );
    // W 0.49452189536827262 4.1225000000000005 5 0.21892390152846042 0.35000000000000003 0
    let mut x = h.x(2);
    x[0] = x[0].rem_euclid(10.0);
    close3(
        x,
        [0.49452189536827262, 4.1225000000000005, 5.0],
        "x wiggle",
    );
    close3(
        h.v(2),
        [0.21892390152846042, 0.35000000000000003, 0.0],
        "v wiggle",
    );
    // timestep change: ERROR: Resetting timestep size is not allowed with fix move
    let e = h.try_cmd("timestep 0.2").unwrap_err();
    assert!(format!("{e:?}").contains("Resetting timestep size is not allowed with fix move"));
}

/// tests/decks/fixes/in.avetime: fix print and fix ave/time files, exactly as lmp writes them.
#[test]
fn print_and_ave_time_files() {
    // the files go to the system temp folder, outside the working folder (the repository)
    dmp::output::set_allow_write_anywhere(true);
    let dir = std::env::temp_dir().join(format!("dmp_fix_avetime_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = |n: &str| dir.join(n).to_string_lossy().to_string();
    let mut h = H::new(
        &["units si", "atom_style sph"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[(1, [1.0, 1.0, 1.0])],
    );
    h.cmd("mass 1 2");
    h.var("a", "step*2");
    h.var("b", "step*step");
    h.cmd("fix ss all store/state 0 x vx");
    h.cmd("fix g all gravity 9.81 vector 1 1 0");
    h.cmd(&format!(
        "fix p all print 3 \"hello $a s=${{b}}\" title \"my title\" file {}",
        p("p.txt")
    ));
    h.cmd("fix 1 all nve");
    h.cmd(&format!(
        "fix at all ave/time 2 2 4 v_a v_b file {}",
        p("at.txt")
    ));
    h.cmd(&format!(
        "fix ar all ave/time 1 1 2 v_a ave running file {}",
        p("ar.txt")
    ));
    h.cmd(&format!(
        "fix aw all ave/time 1 2 2 v_b ave window 2 file {}",
        p("aw.txt")
    ));
    h.cmd("run 9");
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    assert_eq!(
        read("p.txt"),
        "my title\nhello 0 s=0\nhello 6 s=9\nhello 12 s=36\nhello 18 s=81\n"
    );
    assert_eq!(
        read("at.txt"),
        "# Time-averaged data for fix at\n# TimeStep v_a v_b\n4 6 10\n8 14 50\n"
    );
    assert_eq!(
        read("ar.txt"),
        "# Time-averaged data for fix ar\n# TimeStep v_a\n0 0\n2 2\n4 4\n6 6\n8 8\n"
    );
    assert_eq!(
        read("aw.txt"),
        "# Time-averaged data for fix aw\n# TimeStep v_b\n2 2.5\n4 7.5\n6 21.5\n8 43.5\n"
    );
    // S 14 50 8 43.5
    close(h.fix_vector("at", 1), 14.0, "f_at[1]");
    close(h.fix_vector("at", 2), 50.0, "f_at[2]");
    close(h.fix_scalar("ar"), 8.0, "f_ar");
    close(h.fix_scalar("aw"), 43.5, "f_aw");
    // store/state 0: the values at creation
    let k = h.sim().find_fix("ss").unwrap();
    let col = h
        .sim()
        .with_fix(k, |f, s| f.peratom(s, Some(1)))
        .flatten()
        .unwrap();
    assert_eq!(col, vec![1.0]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// fix dt/reset with fix move: "Resetting timestep size is not allowed with fix move" (lmp).
#[test]
fn dt_reset_with_move_is_an_error() {
    let mut h = H::new(
        &["units si", "atom_style sph"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[(1, [1.0, 1.0, 1.0])],
    );
    h.cmd("mass 1 1");
    h.cmd("fix mv all move linear 1.0 0.0 0.0 units box");
    h.cmd("fix dr all dt/reset 1 NULL NULL 0.5 units box");
    let e = h.try_cmd("run 1").unwrap_err();
    assert!(format!("{e:?}").contains("Resetting timestep size is not allowed with fix move"));
}

#[test]
fn argument_errors_name_the_word() {
    let mut h = H::new(
        &["units si", "dimension 2", "atom_style sph"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[],
    );
    h.cmd("mass 1 1");
    for (line, msg) in [
        ("fix g all gravity 1 vectr 0 1 0", "unknown style vectr"),
        ("fix s all setforce 0 0", "Illegal fix setforce command"),
        ("fix s all spring/self 1 xq", "unknown dimension xq"),
        (
            "fix m all move rotate 0 0 0 1 0 0 2",
            "Fix move cannot rotate around non z-axis for 2d problem",
        ),
        (
            "fix a all ave/time 2 3 4 v_x",
            "nrepeat*nevery must be <= nfreq",
        ),
        (
            "fix st all store/state 0 xx",
            "Unknown fix store/state keyword: xx",
        ),
        ("fix m all momentum 10", "need linear or angular"),
    ] {
        let e = h.try_cmd(line).unwrap_err();
        assert!(format!("{e:?}").contains(msg), "{line}: {e:?}");
    }
}

/// tests/decks/fixes/in.misc: momentum (linear 1 1 0 + angular + rescale every 2),
/// aveforce with NULL, gravity chute and spherical.
#[test]
fn momentum_aveforce_gravity_styles() {
    let mut h = H::new(
        &["units si", "atom_style sph", "boundary f f f"],
        [0.0; 3],
        [10.0; 3],
        2,
        &[
            (1, [1.0, 1.0, 1.0]),
            (1, [2.0, 3.0, 1.5]),
            (2, [4.0, 2.0, 2.0]),
            (2, [6.0, 6.0, 6.0]),
        ],
    );
    h.cmd("mass 1 2");
    h.cmd("mass 2 3");
    h.group("m", &[1, 2, 3]);
    h.group("q", &[4]);
    h.set_v(1, [1.0, -2.0, 0.5]);
    h.set_v(2, [3.0, -2.0, 0.5]);
    h.set_v(3, [1.0, 1.0, 0.5]);
    h.set_v(4, [0.1, 0.2, 0.3]);
    for l in [
        "fix 1 all nve",
        "fix gc m gravity 2.0 chute 30.0",
        "fix gs q gravity 1.5 spherical 40 70",
        "fix av m aveforce 0.5 NULL 0.0",
        "fix mo m momentum 2 linear 1 1 0 angular rescale",
        "timestep 0.1",
        "run 3",
    ] {
        h.cmd(l);
    }
    let tol = 1e-10;
    let chk = |a: [f64; 3], b: [f64; 3], w: &str| {
        for d in 0..3 {
            assert!(
                (a[d] - b[d]).abs() < tol * (1.0 + b[d].abs()),
                "{w}[{d}]: {} vs {}",
                a[d],
                b[d]
            );
        }
    };
    chk(
        h.x(1),
        [1.0266441463285689, 0.55362337602887257, 1.0072158007550371],
        "x1",
    );
    chk(
        h.v(1),
        [
            -1.9460585367143111,
            -0.4637662397112749,
            -0.62473310112507363,
        ],
        "v1",
    );
    chk(h.f(1), [2.833333333333333, 0.0, -4.0414518843273806], "f1");
    chk(
        h.x(2),
        [2.9397404760890158, 2.4006522408238795, 1.6723673401363788],
        "x2",
    );
    chk(
        h.v(2),
        [3.1849047608901575, -1.9934775917612026, 1.0267822926883432],
        "v2",
    );
    chk(
        h.x(3),
        [4.1599102517216107, 2.3638162554314985, 2.0759267011420226],
        "x3",
    );
    chk(
        h.v(3),
        [
            -0.5425641494505643,
            1.6381625543149854,
            -0.038660394363405001,
        ],
        "v3",
    );
    chk(
        h.x(4),
        [6.0785896259515244, 6.1007715372149667, 6.1130863596744831],
        "x4",
    );
    chk(
        h.f(4),
        [3.2393083967682936, 2.7181024809977412, 1.5390906449655097],
        "f4",
    );
    close(h.fix_scalar("gc"), -0.3433201562416377, "f_gc");
    close(h.fix_scalar("gs"), -45.681542695199077, "f_gs");
    chk(
        [
            h.fix_vector("av", 1),
            h.fix_vector("av", 2),
            h.fix_vector("av", 3),
        ],
        [6.9999999999999991, 0.0, -12.124355652982143],
        "f_av",
    );
}

/// tests/decks/fixes/in.rigid: one rigid body of 4 atoms (two types), gravity on all, an
/// off-centre addforce on atom 1 (force and torque), Richardson quaternion update.
#[test]
fn rigid_single_body() {
    let mut h = H::new(
        &["units si", "atom_style sph", "boundary f f f"],
        [0.0; 3],
        [10.0; 3],
        2,
        &[
            (1, [4.0, 4.0, 4.0]),
            (1, [5.0, 4.0, 4.0]),
            (1, [4.0, 5.5, 4.5]),
            (2, [4.2, 4.1, 4.3]),
        ],
    );
    h.cmd("mass 1 2");
    h.cmd("mass 2 3");
    h.group("body", &[1, 2, 3, 4]);
    h.group("one", &[1]);
    h.set_v(1, [0.1, -0.2, 0.3]);
    h.set_v(2, [0.5, -0.2, 0.3]);
    h.set_v(3, [0.1, -0.2, -0.4]);
    h.set_v(4, [0.1, -0.2, 0.3]);
    h.cmd("fix r body rigid single");
    h.cmd("fix g body gravity 1.0 vector 0 0 -1");
    h.cmd("fix af one addforce 0.3 0.5 -0.2");
    h.cmd("timestep 0.05");
    h.cmd("run 6");
    let tol = 1e-10;
    let chk = |a: [f64; 3], b: [f64; 3], w: &str| {
        for d in 0..3 {
            assert!(
                (a[d] - b[d]).abs() < tol * (1.0 + b[d].abs()),
                "{w}[{d}]: {} vs {}",
                a[d],
                b[d]
            );
        }
    };
    chk(
        h.x(1),
        [4.0715010041359738, 3.912200876472173, 4.0445729742451535],
        "x1",
    );
    chk(
        h.v(1),
        [
            0.24359302292031118,
            -0.27163736789035009,
            -0.0088265652699288655,
        ],
        "v1",
    );
    chk(
        h.x(3),
        [4.0268066371760973, 5.461771665155565, 4.355752640067303],
        "x3",
    );
    chk(
        h.v(3),
        [
            0.10500304235613514,
            -0.15065895941740665,
            -0.63116414239831586,
        ],
        "v3",
    );
    chk(
        h.x(4),
        [4.2609447292812721, 4.052961859076988, 4.3349131553761833],
        "x4",
    );
    chk(
        h.v(4),
        [
            0.20228529328690853,
            -0.14317427208279973,
            -0.044154439542527846,
        ],
        "v4",
    );
    // 4 atoms, one 3d body: 3·4 − 6 = 6 degrees of freedom removed
    let k = h.sim().find_fix("r").unwrap();
    let bit = h.sim().find_group("all").unwrap();
    let s = &h.ne.sim;
    assert_eq!(s.fixes[k].as_ref().unwrap().dof(s, bit), 6.0);
    for t in 1..=4 {
        let i = h.atom(t);
        assert_eq!(h.sim().atoms.vest[i], [0.0; 3]);
    }
}

/// tests/decks/fixes/in.vars: setforce and addforce with equal- and atom-style variables
/// (setforce NULL), a 2d rigid paddle spinning with only z torque on, enforce2d.
#[test]
fn variables_in_force_fixes_and_2d_paddle() {
    let mut h = H::new(
        &[
            "dimension 2",
            "units si",
            "atom_style sph",
            "boundary f f p",
        ],
        [0.0, 0.0, -0.01],
        [2.0, 2.0, 0.01],
        2,
        &[
            (2, [0.9, 1.0, 0.0]),
            (2, [1.1, 1.0, 0.0]),
            (1, [1.5, 1.5, 0.0]),
            (1, [0.5, 1.5, 0.0]),
        ],
    );
    h.cmd("mass * 1.0");
    h.group("paddle", &[1, 2]);
    h.group("fluid", &[3, 4]);
    h.group("f3", &[3]);
    h.group("f4", &[4]);
    h.var("fe", "0.5*step");
    h.var_style("fa", "atom", "2.0*x-y");
    h.set_v(1, [0.0, -1.0, 0.0]);
    h.set_v(2, [0.0, 1.0, 0.0]);
    for l in [
        "fix r paddle rigid single force * off off off torque * off off on",
        "fix 1 fluid nve",
        "fix sf f3 setforce v_fe v_fa NULL",
        "fix ad f4 addforce v_fa v_fe 0.0",
        "fix ss all store/state 2 xu vy fx",
        "fix e all enforce2d",
        "timestep 0.01",
        "run 5",
    ] {
        h.cmd(l);
    }
    let tol = 1e-10;
    let chk = |a: &[f64], b: &[f64], w: &str| {
        for d in 0..b.len() {
            assert!(
                (a[d] - b[d]).abs() < tol * (1.0 + b[d].abs()),
                "{w}[{d}]: {} vs {}",
                a[d],
                b[d]
            );
        }
    };
    // A 0.91225170757058915 0.9520392121027752 0.47960787897224844 -0.87748292429410857
    let (x, v) = (h.x(1), h.v(1));
    chk(
        &[x[0], x[1], v[0], v[1]],
        &[
            0.91225170757058915,
            0.9520392121027752,
            0.47960787897224844,
            -0.87748292429410857,
        ],
        "paddle atom 1",
    );
    // C 1.5010000000000001 1.5018748350182494 0.0625 0.074993127149851249 2.5 1.5001251649817509 0 0
    let (x, v, f) = (h.x(3), h.v(3), h.f(3));
    chk(
        &[x[0], x[1], v[0], v[1], f[0], f[1]],
        &[
            1.5010000000000001,
            1.5018748350182494,
            0.0625,
            0.074993127149851249,
            2.5,
            1.5001251649817509,
        ],
        "setforce atom",
    );
    chk(
        &[h.fix_vector("sf", 1), h.fix_vector("sf", 2)],
        &[0.0, 0.0],
        "f_sf",
    );
    // D 0.49937464495699774 1.5010000000000001 -0.025033756950630034 0.0625 -3.5016887299714017
    let (x, v) = (h.x(4), h.v(4));
    chk(
        &[x[0], x[1], v[0], v[1], h.fix_scalar("ad")],
        &[
            0.49937464495699774,
            1.5010000000000001,
            -0.025033756950630034,
            0.0625,
            -3.5016887299714017,
        ],
        "addforce atom",
    );
    // store/state every 2: last stored at step 4; at creation x(3) = 1.5
    let k = h.sim().find_fix("ss").unwrap();
    let xu = h
        .sim()
        .with_fix(k, |f, s| f.peratom(s, Some(1)))
        .flatten()
        .unwrap();
    assert_eq!(xu.len(), 4);
    assert!(xu[h.atom(3)] > 1.5 && xu[h.atom(3)] < x[0].max(1.501));
}

/// tests/decks/fixes/in.movevar: fix move variable with an equal-style displacement and
/// velocity in x, an atom-style velocity only in y (x += dt·v), NVE under addforce in z.
#[test]
fn move_variable() {
    let mut h = H::new(
        &["units si", "atom_style sph", "boundary f f f"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[(1, [2.0, 3.0, 4.0]), (1, [5.0, 5.0, 5.0])],
    );
    h.cmd("mass 1 2");
    h.var("dx", "0.5*sin(time)");
    h.var("vx", "0.5*cos(time)");
    h.var_style("vy", "atom", "0.1*x");
    h.cmd("fix mv all move variable v_dx NULL NULL v_vx v_vy NULL");
    h.cmd("fix g all addforce 0.0 0.0 1.0");
    h.cmd("timestep 0.1");
    h.cmd("run 4");
    // A 2.1947091711543254 3.0829701147705157 4.0400000000000009 0.46053049700144255 0.21477601033306698 0.19999999999999998
    close3(
        h.x(1),
        [2.1947091711543254, 3.0829701147705157, 4.0400000000000009],
        "x1",
    );
    close3(
        h.v(1),
        [
            0.46053049700144255,
            0.21477601033306698,
            0.19999999999999998,
        ],
        "v1",
    );
    // B 5.194709171154325 5.2029701147705154 5.0400000000000009 0.46053049700144255 0.51477601033306708 0.19999999999999998
    close3(
        h.x(2),
        [5.194709171154325, 5.2029701147705154, 5.0400000000000009],
        "x2",
    );
    close3(
        h.v(2),
        [
            0.46053049700144255,
            0.51477601033306708,
            0.19999999999999998,
        ],
        "v2",
    );
}

/// lmp: `fix_modify v energy yes` on fix viscous → "Fix v viscous does not support fix_modify
/// energy command"; `energy no` is accepted; enforce2d in 3d is an error at run init only.
#[test]
fn fix_modify_energy_and_enforce2d_3d() {
    let mut h = H::new(
        &["units si", "atom_style sph"],
        [0.0; 3],
        [10.0; 3],
        1,
        &[(1, [1.0, 1.0, 1.0])],
    );
    h.cmd("mass 1 1");
    h.cmd("fix v all viscous 1.0");
    let e = h.try_cmd("fix_modify v energy yes").unwrap_err();
    assert!(format!("{e:?}").contains("Fix v viscous does not support fix_modify energy command"));
    h.cmd("fix_modify v energy no");
    h.cmd("fix e all enforce2d");
    let e = h.try_cmd("run 0").unwrap_err();
    assert!(format!("{e:?}").contains("Cannot use fix enforce2d with 3d simulation"));
}
