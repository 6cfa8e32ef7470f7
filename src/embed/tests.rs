//! Unit tests of the embedding session.

use super::*;

fn session() -> Session {
    let args: Vec<String> = ["-log", "none", "-screen", "none", "-var", "n", "4"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut s = Session::new(&args).expect("session");
    s.commands_string(
        "units lj\natom_style atomic\nlattice sc 1.0\nregion b block 0 ${n} 0 4 0 4\n\
         create_box 1 b\ncreate_atoms 1 box\nmass 1 1.0\nvelocity all create 1.0 87287\n\
         pair_style soft 1.0\npair_coeff 1 1 1.0\nfix 1 all nve\nthermo 10\n",
    )
    .expect("setup");
    s
}

#[test]
fn state_persists_between_calls_and_errors_keep_the_session() {
    let mut s = session();
    assert_eq!(s.natoms(), 64);
    s.command("run 10").expect("run");
    let e = s.command("pair_coeff 1 1 bogus").unwrap_err();
    assert!(e.to_string().contains("bogus"), "{e}");
    s.command("run 10").expect("run after an error");
    assert_eq!(s.extract_global("ntimestep"), Some(Value::Int(20)));
    let t = s.last_thermo().expect("thermo").expect("after a run");
    assert_eq!(t[0].name, "Step");
    assert!(t[0].int && t[0].value == 20.0);
    let pe = s.get_thermo("pe").expect("pe");
    let col = t
        .iter()
        .find(|f| f.name == "E_pair")
        .expect("E_pair column");
    assert_eq!(col.value, pe);
}

#[test]
fn gather_scatter_round_trip_by_id() {
    let mut s = session();
    let mut x = s.gather("x", 3).expect("gather");
    assert_eq!(x.len(), 64 * 3);
    x[0] += 0.125;
    s.scatter("x", 3, &x).expect("scatter");
    assert_eq!(s.gather("x", 3).expect("gather"), x);
    assert!(s.gather("bogus", 1).is_err());
    assert!(s.scatter("type", 1, &vec![5.0; 64]).is_err());
}

#[test]
fn interrupt_stops_a_run_and_the_session_goes_on() {
    let mut s = session();
    interrupt();
    let e = s.command("run 1000").unwrap_err();
    assert!(e.msg.contains("interrupted"), "{e}");
    let step = s.sim().ntimestep;
    assert!(step < 1000, "stopped at {step}");
    s.command("run 5").expect("runs again");
    assert_eq!(s.sim().ntimestep, step + 5);
}
