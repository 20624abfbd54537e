#pragma once
// Observability report of the augmented pair (Abar, Cbar) of eq. (23): the PBH test per distinct
// eigenvalue, the modes named by their state labels, and the unobservable subspace that the
// region and decay constraints leave alone (docs/regions_h2.md, section 4).

#include "filtersynth/lmi/expression.hpp"
#include "filtersynth/theorem1/plant.hpp"

#include <complex>
#include <string>
#include <vector>

namespace filtersynth::synthesis {

/// Thresholds of the PBH test, relative to ||[A; C]||_2.
struct ObservabilityThresholds {
  /// sigma_min below this: unobservable. An exactly unobservable mode has sigma_min at the
  /// rounding level (the INS: 5e-28); weakly observable ones sit far above it (INS: 1e-12 and up).
  double unobservable = 1e-13;
  double weak = 1e-6;  ///< sigma_min below this (and above the first): weakly observable.
};

/// The PBH test of one distinct eigenvalue lambda of A: singular values of [lambda I - A; C].
struct ModeObservability {
  std::complex<double> eigenvalue;  ///< 1/s; modes with Im < 0 are covered by their conjugate.
  int multiplicity = 1;             ///< Eigenvalues of A grouped into this one.
  double pbh_sigma = 0.0;           ///< sigma_min([lambda I - A; C]) / ||[A; C]||_2.
  int unobservable_dimension = 0;   ///< Singular values below the unobservable threshold.
  std::string classification;       ///< "observable", "weakly observable" or "unobservable".
  /// Labels carrying at least 5 % of the weakest direction's squared weight, largest first, each
  /// with its weight ("eps_E 0.71").
  std::vector<std::string> states;
};

/// PBH report of (A, C) and the unobservable subspace.
struct ObservabilityReport {
  std::vector<ModeObservability> modes;
  /// N x k orthonormal real basis of the unobservable eigenvectors (k = 0 if there are none);
  /// A-invariant and annihilated by C to the tolerances of the test.
  Matrix unobservable_basis;
  std::vector<std::complex<double>> unobservable_eigenvalues;  ///< With multiplicity k in total.
  /// What the design did because of unobservable modes, each with its reason.
  std::vector<std::string> notes;
  /// Number of modes of the given classification.
  int count(const std::string& classification) const;
};

/// The PBH test of (A, C) per distinct eigenvalue (eigenvalues closer than 1e-6 ||A|| grouped),
/// in the units A and C are given in (use the solver's units: there the states are O(1)).
/// `labels` names the N states (empty: x1..xN). @throws std::invalid_argument on inconsistent
/// sizes or NaN/Inf.
ObservabilityReport observability_report(const Matrix& A, const Matrix& C,
                                         const std::vector<std::string>& labels,
                                         const ObservabilityThresholds& thresholds = {});

/// The shift of Abar that LMI (29) is written for with a decay rate sigma (docs/regions_h2.md,
/// section 4): sigma I, or sigma (I - Tu Tu') (the observable part only) when
/// `observable_part_only` and an unobservable mode of `report` lies at Re >= -sigma; `note` (if
/// not null) then receives the reason. n x n, in the units the report was computed in.
Matrix decay_shift(const ObservabilityReport& report, int n, double sigma,
                   bool observable_part_only, std::string* note = nullptr);

/// The labels of the augmented state X = [x; w; wf] (eq. (23)) from the plant's labels; missing
/// names become x1.., w1.., wf1...
std::vector<std::string> augmented_state_labels(const StateLabels& labels, int nx, int nw, int nf);

/// One line per mode ("-2.78e-04 1/s (x3): unobservable, sigma 3.1e-20, eps_N 0.50 eps_E 0.50"),
/// then the notes: the text `filtersynth synth` prints.
std::string to_text(const ObservabilityReport& report);

}  // namespace filtersynth::synthesis
