//! The operator table that `op/3` changes and the reader and writer consult.
//!
//! Defaults are ISO 13211-1 table 7 plus the operators SWI-Prolog users write
//! every day (`dynamic`, `discontiguous`, `initialization`, `table`, `=>`, `:=`
//! and `=>`). One table is shared by every engine of a program.

use crate::term::Atom;
use rustc_hash::FxHashMap;

/// Operator types (ISO 6.3.4.1).
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum OpType {
    /// infix, non-associative
    Xfx,
    /// infix, right-associative
    Xfy,
    /// infix, left-associative
    Yfx,
    /// prefix, associative
    Fy,
    /// prefix, non-associative
    Fx,
    /// postfix, non-associative
    Xf,
    /// postfix, associative
    Yf,
}

impl OpType {
    /// Every operator type, infix, prefix, then postfix.
    pub const ALL: [OpType; 7] = [
        OpType::Xfx,
        OpType::Xfy,
        OpType::Yfx,
        OpType::Fy,
        OpType::Fx,
        OpType::Xf,
        OpType::Yf,
    ];

    /// Parse `xfx`, `fy`, ...
    pub fn from_name(s: &str) -> Option<OpType> {
        Some(match s {
            "xfx" => OpType::Xfx,
            "xfy" => OpType::Xfy,
            "yfx" => OpType::Yfx,
            "fy" => OpType::Fy,
            "fx" => OpType::Fx,
            "xf" => OpType::Xf,
            "yf" => OpType::Yf,
            _ => return None,
        })
    }

    /// The type's name.
    pub fn name(self) -> &'static str {
        match self {
            OpType::Xfx => "xfx",
            OpType::Xfy => "xfy",
            OpType::Yfx => "yfx",
            OpType::Fy => "fy",
            OpType::Fx => "fx",
            OpType::Xf => "xf",
            OpType::Yf => "yf",
        }
    }

    /// Which of the three classes the type belongs to.
    pub fn class(self) -> OpClass {
        match self {
            OpType::Xfx | OpType::Xfy | OpType::Yfx => OpClass::Infix,
            OpType::Fy | OpType::Fx => OpClass::Prefix,
            OpType::Xf | OpType::Yf => OpClass::Postfix,
        }
    }

    /// Maximum priorities of the (left, right) arguments for an operator of
    /// priority `p`; prefix operators use `right`, postfix ones `left`.
    pub fn arg_priorities(self, p: u32) -> (u32, u32) {
        match self {
            OpType::Xfx => (p - 1, p - 1),
            OpType::Xfy => (p - 1, p),
            OpType::Yfx => (p, p - 1),
            OpType::Fy => (0, p),
            OpType::Fx => (0, p - 1),
            OpType::Xf => (p - 1, 0),
            OpType::Yf => (p, 0),
        }
    }
}

/// Prefix, infix or postfix.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum OpClass {
    /// `fx`, `fy`
    Prefix,
    /// `xfx`, `xfy`, `yfx`
    Infix,
    /// `xf`, `yf`
    Postfix,
}

/// One operator definition.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct OpDef {
    /// 1..1200
    pub priority: u32,
    /// Its type.
    pub typ: OpType,
}

/// All operators currently defined.
#[derive(Clone, Debug, Default)]
pub struct OpTable {
    prefix: FxHashMap<Atom, OpDef>,
    infix: FxHashMap<Atom, OpDef>,
    postfix: FxHashMap<Atom, OpDef>,
}

impl OpTable {
    /// ISO's table plus SWI-Prolog's everyday operators.
    pub fn with_defaults() -> OpTable {
        let mut t = OpTable::default();
        let defs: &[(u32, OpType, &[&str])] = &[
            (1200, OpType::Xfx, &[":-", "-->", "=>"]),
            (1200, OpType::Fx, &[":-", "?-"]),
            (
                1150,
                OpType::Fx,
                &[
                    "dynamic",
                    "discontiguous",
                    "initialization",
                    "meta_predicate",
                    "module_transparent",
                    "multifile",
                    "public",
                    "thread_local",
                    "table",
                    "volatile",
                    "thread_initialization",
                ],
            ),
            (1100, OpType::Xfy, &[";"]),
            (1105, OpType::Xfy, &["|"]),
            (1050, OpType::Xfy, &["->", "*->"]),
            (1000, OpType::Xfy, &[","]),
            (800, OpType::Xfx, &[":="]),
            (900, OpType::Fy, &["\\+"]),
            (
                700,
                OpType::Xfx,
                &[
                    "=", "\\=", "==", "=@=", "\\=@=", "\\==", "@<", "@>", "@=<", "@>=", "=..",
                    "is", "=:=", "=\\=", "<", ">", "=<", ">=", ">:<", ":<", "as",
                ],
            ),
            (600, OpType::Xfy, &[":"]),
            (500, OpType::Yfx, &["+", "-", "/\\", "\\/"]),
            (
                400,
                OpType::Yfx,
                &[
                    "*", "/", "//", "rem", "mod", "div", "<<", ">>", "xor", "rdiv",
                ],
            ),
            (200, OpType::Xfx, &["**"]),
            (200, OpType::Xfy, &["^"]),
            (200, OpType::Fy, &["-", "+", "\\"]),
            (100, OpType::Yfx, &["."]),
            (1, OpType::Fx, &["$"]),
        ];
        for (p, ty, names) in defs {
            for n in names.iter() {
                t.add(*p, *ty, Atom::new(n));
            }
        }
        t
    }

    /// The prefix definition of `a`, if any.
    pub fn prefix(&self, a: Atom) -> Option<OpDef> {
        self.prefix.get(&a).copied()
    }
    /// The infix definition of `a`, if any.
    pub fn infix(&self, a: Atom) -> Option<OpDef> {
        self.infix.get(&a).copied()
    }
    /// The postfix definition of `a`, if any.
    pub fn postfix(&self, a: Atom) -> Option<OpDef> {
        self.postfix.get(&a).copied()
    }
    /// Is `a` an operator of any class?
    pub fn is_op(&self, a: Atom) -> bool {
        self.prefix.contains_key(&a) || self.infix.contains_key(&a) || self.postfix.contains_key(&a)
    }

    /// Define (or with priority 0, remove) an operator. Checking the ISO
    /// permission rules (`,` cannot change, no infix and postfix of the same
    /// name) is the caller's business (`op/3`).
    pub fn add(&mut self, priority: u32, typ: OpType, a: Atom) {
        let map = match typ.class() {
            OpClass::Prefix => &mut self.prefix,
            OpClass::Infix => &mut self.infix,
            OpClass::Postfix => &mut self.postfix,
        };
        if priority == 0 {
            map.remove(&a);
        } else {
            map.insert(a, OpDef { priority, typ });
        }
    }

    /// Every definition, for `current_op/3`, sorted for stable enumeration.
    pub fn all(&self) -> Vec<(u32, OpType, Atom)> {
        let mut v: Vec<(u32, OpType, Atom)> = self
            .prefix
            .iter()
            .chain(self.infix.iter())
            .chain(self.postfix.iter())
            .map(|(a, d)| (d.priority, d.typ, *a))
            .collect();
        v.sort_by(|x, y| x.2.name().cmp(y.2.name()).then(x.0.cmp(&y.0)));
        v
    }
}
