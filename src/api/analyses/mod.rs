//! The registry: every analysis once (`analyses![]` below), one file each. From this one
//! list come each analysis's POST and GET routes with their documentation and body limit, its
//! batch dispatch, [`ANALYSES`] and the spec's enum of them. Only this module imports the
//! analysis modules, and none of them imports another: what several read is in
//! [`crate::api::inputs`].

pub mod amplitude;
pub mod balancing;
pub mod base_excitation;
pub mod damage_spectrum;
pub mod damping;
pub mod equivalent;
pub mod fatigue_damage;
pub mod field_balancing;
pub mod forced_response;
pub mod free_response;
pub mod frf;
pub mod identify;
pub mod impact;
pub mod random_synthesis;
pub mod random_vibration;
pub mod rotating_imbalance;
pub mod severity;
pub mod shock;
pub mod shock_synthesis;
pub mod spectral_density;
pub mod stability;
pub mod transient;

use crate::api::analysis;
use crate::api::config::DEFAULT_MAX_BODY_BYTES;
use crate::api::ctx::AppState;
use crate::api::ctx::Ctx;
use crate::api::inputs::named::name_set;
use crate::api::response::error::ApiError;
use axum::response::Response;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

name_set!(
    /// An analysis, as its route names it.
    Analysis,
    "An analysis, as in its route `/v1/<analysis>`.",
    crate::api::inputs::named::strings(ANALYSES)
);

/// Every analysis, once: its type (see [`analysis::Analysis`]) and its documented POST
/// handler. This one list makes its POST and GET routes, its body limit, its batch dispatch
/// and [`ANALYSES`].
macro_rules! analyses {
    ($($module:ident :: $ty:ident => $handler:ident),* $(,)?) => {
        /// The analyses, as their routes `/v1/<analysis>` and batch items name them.
        pub const ANALYSES: [&str; [$(stringify!($ty)),*].len()] =
            [$(<$module::$ty as analysis::Analysis>::NAME),*];

        /// The analyses' routes, POST documented and GET beside it.
        pub fn analysis_routes(router: OpenApiRouter<AppState>) -> OpenApiRouter<AppState> {
            router $(.merge(registered::<$module::$ty>(routes!($module::$handler))))*
        }

        /// Each analysis's [`analysis::Analysis::PLOT_DEFAULTS`], by name.
        pub fn plot_defaults() -> Vec<(&'static str, &'static [analysis::PlotDefault])> {
            vec![$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::PLOT_DEFAULTS,
            )),*]
        }

        /// Each analysis's [`analysis::Analysis::SCALES`], by name, where it has one.
        pub fn scales() -> Vec<(&'static str, analysis::Scales)> {
            [$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::SCALES,
            )),*]
            .into_iter()
            .filter_map(|(name, s)| Some((name, s?)))
            .collect()
        }

        /// Each analysis's [`analysis::Analysis::SUMMARY`], by name.
        pub fn summaries() -> Vec<(&'static str, &'static [(&'static str, &'static str)])> {
            vec![$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::SUMMARY,
            )),*]
        }

        /// The analyses whose tables need a larger body than the service's default limit, with
        /// the limit each takes (`max(MAX_BODY_BYTES, its own)`): for `--help` and the README,
        /// which a test holds to this list.
        pub fn large_body_routes() -> Vec<(&'static str, usize)> {
            [$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::MIN_BODY_BYTES,
            )),*]
            .into_iter()
            .filter(|(_, bytes)| *bytes > DEFAULT_MAX_BODY_BYTES)
            .collect()
        }

        /// The answer to a batch item naming `analysis`, or `None` when there is no such
        /// analysis.
        pub fn answer_item(
            analysis: &str,
            body: serde_json::Value,
            ctx: Ctx,
        ) -> Option<futures_util::future::BoxFuture<'static, Result<Response, ApiError>>> {
            $(
                if analysis == <$module::$ty as analysis::Analysis>::NAME {
                    return Some(Box::pin(analysis::answer::<$module::$ty>(body, ctx)));
                }
            )*
            None
        }
    };
}

analyses![
    free_response::FreeResponse => free_response,
    forced_response::ForcedResponse => forced_response,
    base_excitation::BaseExcitation => base_excitation,
    rotating_imbalance::RotatingImbalance => rotating_imbalance,
    balancing::BalancingLimit => balancing_limit,
    damping::DampingConversions => damping_conversions,
    transient::TransientAnalysis => transient_response,
    impact::Impact => impact,
    equivalent::EquivalentSystem => equivalent_system,
    stability::Stability => stability,
    stability::RootLocus => root_locus,
    amplitude::AmplitudeConversions => amplitude_conversions,
    shock::ShockResponseSpectrum => shock_response_spectrum,
    spectral_density::SpectralDensity => spectral_density,
    fatigue_damage::FatigueDamage => fatigue_damage,
    damage_spectrum::DamageSpectrum => damage_spectrum,
    random_vibration::RandomVibration => random_vibration,
    random_synthesis::RandomSynthesis => random_synthesis,
    shock_synthesis::ShockSynthesis => shock_synthesis,
    severity::VibrationSeverity => vibration_severity,
    field_balancing::FieldBalancing => field_balancing,
    frf::FrfAnalysis => frf,
    identify::Identify => identify,
];

/// The request objects whose `type` picks the fields they take, by schema name, with those
/// fields for each type: the spec's `x-variants`, from the lists their readers check.
pub fn variants() -> Vec<(&'static str, serde_json::Value)> {
    vec![
        ("ExcitationInput", transient::variants()),
        ("ShockInput", shock::variants()),
        ("RecordInput", identify::variants()),
    ]
}

/// An analysis's routes: its documented POST and its GET (the POST reads its body within
/// the analysis's limit: [`analysis::post`]).
fn registered<A: analysis::Analysis>(
    post: utoipa_axum::router::UtoipaMethodRouter<AppState>,
) -> OpenApiRouter<AppState> {
    let path = format!("/v1/{}", A::NAME);
    // GET first: a 405's `Allow` lists the methods in the order they were added.
    OpenApiRouter::new()
        .route(&path, axum::routing::get(analysis::get::<A>))
        .routes(post)
}

#[cfg(test)]
mod tests {
    use super::*;
    use utoipa::PartialSchema;

    #[test]
    fn the_analysis_and_excitation_sets_list_what_the_code_uses() {
        let enum_of = |s: utoipa::openapi::RefOr<utoipa::openapi::schema::Schema>| {
            serde_json::to_value(s).unwrap_or_default()["enum"]
                .as_array()
                .map_or(0, Vec::len)
        };
        assert_eq!(enum_of(Analysis::schema()), ANALYSES.len());
        assert_eq!(enum_of(transient::Kind::schema()), 11);
    }
}
