#pragma once
/// @file
/// The names of the core's enums in files and on the command line, each table written once:
/// project files (docs/project-format.md), the CLI's options and the export headers all read and
/// write these words. Table order is also the order the window lists the choices in.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/design.h"
#include "core/plant.h"
#include "core/project.h"
#include "core/sim/paa.h"
#include "core/sim/scenario.h"

namespace waterbed::io {

template <typename E>
struct EnumName {
    E value;
    const char* name;
};

inline constexpr EnumName<Arithmetic> kArithmeticNames[] = {
    {Arithmetic::Double, "double"}, {Arithmetic::Float32, "float32"}, {Arithmetic::Fixed, "fixed"}};
inline constexpr EnumName<Rounding> kRoundingNames[] = {{Rounding::Round, "round"},
                                                        {Rounding::Floor, "floor"}};
inline constexpr EnumName<SectionStructure> kSectionStructureNames[] = {
    {SectionStructure::Df1, "df1"}, {SectionStructure::Df2t, "df2t"}};
inline constexpr EnumName<Method> kMethodNames[] = {{Method::Direct, "direct"},
                                                    {Method::MultiQ, "multi"}};
inline constexpr EnumName<FixedZero::Kind> kFixedZeroKindNames[] = {
    {FixedZero::Kind::Dc, "dc"},
    {FixedZero::Kind::Nyquist, "nyquist"},
    {FixedZero::Kind::Real, "real"},
    {FixedZero::Kind::Pair, "pair"}};
inline constexpr EnumName<TfSpec::Form> kTfFormNames[] = {{TfSpec::Form::Z, "z"},
                                                          {TfSpec::Form::ZInverse, "zinv"},
                                                          {TfSpec::Form::Zpk, "zpk"},
                                                          {TfSpec::Form::S, "s"}};
inline constexpr EnumName<DiscretizeMethod> kDiscretizeMethodNames[] = {
    {DiscretizeMethod::Zoh, "zoh"},
    {DiscretizeMethod::Tustin, "tustin"},
    {DiscretizeMethod::Matched, "matched"}};
inline constexpr EnumName<MeasuredFrf::Convention> kFrfConventionNames[] = {
    {MeasuredFrf::Convention::ReIm, "re_im"},
    {MeasuredFrf::Convention::MagDbPhaseDeg, "mag_db_phase_deg"}};
inline constexpr EnumName<InverseRule::Kind> kInverseKindNames[] = {
    {InverseRule::Kind::Move, "move"},
    {InverseRule::Kind::Mirror, "mirror"},
    {InverseRule::Kind::Given, "given"},
    {InverseRule::Kind::Selective, "selective"}};
inline constexpr EnumName<sim::Injection> kInjectionNames[] = {
    {sim::Injection::Input, "input"},
    {sim::Injection::Output, "output"},
    {sim::Injection::Primary, "primary"}};
inline constexpr EnumName<sim::PaaAlgorithm> kPaaAlgorithmNames[] = {
    {sim::PaaAlgorithm::Rls, "rls"},
    {sim::PaaAlgorithm::OutputError, "oe"},
    {sim::PaaAlgorithm::RlsThenOe, "rls-oe"}};
inline constexpr EnumName<sim::OeVariant> kOeVariantNames[] = {
    {sim::OeVariant::FilteredRegressor, "filtered-regressor"},
    {sim::OeVariant::FixedCompensator, "fixed-compensator"}};

/// The name of `v` in `table`; "" if it is not listed (the tests check that every enumerator is).
template <typename E, std::size_t N>
constexpr const char* nameOf(const EnumName<E> (&table)[N], E v) {
    for (const EnumName<E>& e : table) {
        if (e.value == v) {
            return e.name;
        }
    }
    return "";
}

/// The enumerator called exactly `name`, or nullopt.
template <typename E, std::size_t N>
constexpr std::optional<E> fromName(const EnumName<E> (&table)[N], std::string_view name) {
    for (const EnumName<E>& e : table) {
        if (name == e.name) {
            return e.value;
        }
    }
    return std::nullopt;
}

/// Position of `v` in `table` (the window's combo boxes list the table in order); 0 if absent.
template <typename E, std::size_t N>
constexpr int indexOf(const EnumName<E> (&table)[N], E v) {
    for (std::size_t i = 0; i < N; ++i) {
        if (table[i].value == v) {
            return static_cast<int>(i);
        }
    }
    return 0;
}

/// The names for a message: `quote` around each, `sep` between them and `last` before the last
/// ("direct or multi", "\"z\", \"zinv\", \"zpk\"").
template <typename E, std::size_t N>
std::string nameList(const EnumName<E> (&table)[N], const char* sep, const char* last,
                     const char* quote = "") {
    std::string s;
    for (std::size_t i = 0; i < N; ++i) {
        if (i > 0) {
            s += i + 1 == N ? last : sep;
        }
        s += std::string(quote) + table[i].name + quote;
    }
    return s;
}

}  // namespace waterbed::io
