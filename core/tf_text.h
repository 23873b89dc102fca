#pragma once
/// @file
/// Transfer functions as engineers paste them: MATLAB/Octave vectors (`[1 -1.978 0.9788]`,
/// `-0.5+0.2i`), a `tf(...)`, `zpk(...)` or `filt(...)` line, and small coefficient files with
/// one vector per line (`num: ...`, `den: ...`). Qt-free, so the window, the CLI and the fuzz
/// targets share one parser. Every refusal is an InputError whose field() is the `field` (or
/// "SOURCE:LINE") given and whose message says what was expected.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/project.h"

namespace waterbed {

/// A parsed transfer function in one of the project forms and the sample time the text gave.
struct ParsedTf {
    /// Z for tf(num, den, Ts), Zpk for zpk(z, p, k, Ts), ZInverse for filt(num, den, Ts), S for a
    /// continuous model (Ts = 0 or no Ts: MATLAB's tf(num, den) is continuous; discretize is
    /// left at ZOH for the caller to set).
    TfSpec spec;
    /// Sample time in seconds; nullopt if not given or -1 (MATLAB's "unspecified").
    std::optional<double> ts;
};

/// Longest text the parsers read (a pasted line or a coefficient file, not a data file).
constexpr std::size_t kMaxTfTextBytes = 1 << 20;

/// A MATLAB-style vector: `[1 -1.978 0.9788]`, `[1, 2, 3]`, `[1; 2]` (a column), `1 2 3`
/// (brackets optional), `[]`. Elements are numbers (`1e-3`, `.5`, a leading `+`) or complex
/// literals `-0.5+0.2i`, `3j`, `-i`. MATLAB's rule for signs: `[1 -2]` holds two elements,
/// `[1 - 2]` and `[1 + 2i]` one expression; the only expression read is real +/- imaginary,
/// anything else (`1 - 2`, `2*pi`) is refused. A matrix (several rows of several elements),
/// Inf and NaN are refused.
/// @throws InputError naming `field` and the element
std::vector<cplx> parseMatlabVector(std::string_view text, const std::string& field);
/// parseMatlabVector with real elements only. @throws InputError
std::vector<double> parseRealVector(std::string_view text, const std::string& field);

/// One MATLAB/Octave constructor call, as pasted from a command window:
/// `tf(num, den, Ts)`, `tf(num, den)` (continuous), `zpk(z, p, k, Ts)`, `zpk(z, p, k)`
/// (continuous), `filt(num, den, Ts)` (ascending powers of z^-1, Ts optional). Arguments are
/// vectors or scalars as parseMatlabVector reads them. Optional trailing name-value pairs
/// 'InputDelay', 'OutputDelay', 'IODelay' (discrete models, in samples) add up to delaySamples.
/// A trailing `;` and a leading `NAME =` are ignored.
/// @throws InputError naming `field`
ParsedTf parseMatlabTf(std::string_view text, const std::string& field);

/// A coefficient file: one `key: value` (or `key = value`, or `key, v1, v2, ...`) per line, `#`
/// and `%` start comments. Keys (case-insensitive): num, den (vectors), zeros, poles (complex
/// vectors), k (scalar), ts or fs (seconds / Hz), form (z | zinv | s: how num/den read; default
/// z, descending powers as MATLAB's tf; with zeros/poles/k: z-plane unless form s),
/// discretize (zoh | tustin | matched), prewarpHz, delaySamples. Either num and den, or zeros,
/// poles and k. A file that holds a single tf/zpk/filt call is read by parseMatlabTf.
/// @throws InputError whose field is "SOURCE:LINE" (or SOURCE for a missing key)
ParsedTf parseCoefficientText(std::string_view text, const std::string& source);

}  // namespace waterbed
