//! Every fuzz target over its committed seed corpus (`fuzz/corpus/<target>/`)
//! and every input a fuzzer ever crashed it with (`fuzz/regressions/<target>/`):
//! the libFuzzer runs need cargo-fuzz and a nightly toolchain, this needs neither.
use std::path::PathBuf;

#[test]
fn every_target_over_its_corpus_and_regressions() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    for (name, f) in fuzz_harness::TARGETS {
        let mut n = [0usize; 2];
        for (i, sub) in ["corpus", "regressions"].iter().enumerate() {
            let dir = root.join(sub).join(name);
            let Ok(rd) = std::fs::read_dir(&dir) else {
                continue;
            };
            for e in rd {
                let p = e.unwrap().path();
                let accepted = f(&std::fs::read(&p).unwrap());
                // A seed the parser rejects whole would teach the fuzzer nothing.
                assert!(
                    i == 1 || accepted > 0,
                    "seed {} accepted nothing",
                    p.display()
                );
                n[i] += 1;
            }
        }
        println!("{name}: {} corpus inputs, {} regression inputs", n[0], n[1]);
        assert!(n[0] > 0, "{name}: no seed corpus in fuzz/corpus/{name}");
    }
}

#[test]
fn every_target_survives_edge_inputs() {
    let inputs: [&[u8]; 5] = [
        b"",
        b"\0",
        &[0xFF; 300],
        b"(1.0) can0 100#",
        b"LDVCAP1\n\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff",
    ];
    for (_, f) in fuzz_harness::TARGETS {
        for i in inputs {
            let _ = f(i);
        }
    }
}
