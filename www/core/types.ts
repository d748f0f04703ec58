/**
 * The boundary types of www/: every value that crosses from Rust, generated from the Rust
 * types by ts-rs (`cargo test --test it ts_types` writes www/gen/; none is written again by
 * hand here), and the few shapes made of them. Types only: importing this module loads
 * nothing.
 *
 * @module
 */
import type { Action } from "../gen/Action";
import type { AgentId } from "../gen/AgentId";
import type { AgentState } from "../gen/AgentState";
import type { AgentView } from "../gen/AgentView";
import type { Answer } from "../gen/Answer";
import type { ApartmentInfo } from "../gen/ApartmentInfo";
import type { ApartmentView } from "../gen/ApartmentView";
import type { Belief } from "../gen/Belief";
import type { BeliefPoint } from "../gen/BeliefPoint";
import type { BeliefView } from "../gen/BeliefView";
import type { Candidate } from "../gen/Candidate";
import type { CandidateView } from "../gen/CandidateView";
import type { Choice } from "../gen/Choice";
import type { Effect } from "../gen/Effect";
import type { End } from "../gen/End";
import type { Entity } from "../gen/Entity";
import type { Failure } from "../gen/Failure";
import type { FurnId } from "../gen/FurnId";
import type { FurnitureView } from "../gen/FurnitureView";
import type { Goal } from "../gen/Goal";
import type { GoalPred } from "../gen/GoalPred";
import type { GoalView } from "../gen/GoalView";
import type { Guess } from "../gen/Guess";
import type { GuessAt } from "../gen/GuessAt";
import type { GuessOptions } from "../gen/GuessOptions";
import type { Hand } from "../gen/Hand";
import type { HelpEdge } from "../gen/HelpEdge";
import type { HelperEntry } from "../gen/HelperEntry";
import type { HelperKind } from "../gen/HelperKind";
import type { HelperOptions } from "../gen/HelperOptions";
import type { HelperSuggestion } from "../gen/HelperSuggestion";
import type { HelperView } from "../gen/HelperView";
import type { LastView } from "../gen/LastView";
import type { LogEntry } from "../gen/LogEntry";
import type { MainKind } from "../gen/MainKind";
import type { ObjId } from "../gen/ObjId";
import type { ObjectView } from "../gen/ObjectView";
import type { OptionSpec } from "../gen/OptionSpec";
import type { Owner } from "../gen/Owner";
import type { ParticleInfo } from "../gen/ParticleInfo";
import type { ParticleView } from "../gen/ParticleView";
import type { Placement } from "../gen/Placement";
import type { PosteriorRow } from "../gen/PosteriorRow";
import type { Protocol } from "../gen/Protocol";
import type { Question } from "../gen/Question";
import type { RolloutConfig } from "../gen/RolloutConfig";
import type { RoomId } from "../gen/RoomId";
import type { RoomView } from "../gen/RoomView";
import type { Row } from "../gen/Row";
import type { SceneView } from "../gen/SceneView";
import type { SlotEntry } from "../gen/SlotEntry";
import type { State } from "../gen/State";
import type { StepRecord } from "../gen/StepRecord";
import type { StepRow } from "../gen/StepRow";
import type { StepTimes } from "../gen/StepTimes";
import type { Target } from "../gen/Target";
import type { TaskInfo } from "../gen/TaskInfo";
import type { TaskType } from "../gen/TaskType";
import type { TrialData } from "../gen/TrialData";
import type { TrialPlan } from "../gen/TrialPlan";
import type { TrialRow } from "../gen/TrialRow";
import type { TrialTimes } from "../gen/TrialTimes";
import type { Verdict } from "../gen/Verdict";
import type { View } from "../gen/View";

export type {
  Action,
  AgentId,
  AgentState,
  AgentView,
  Answer,
  ApartmentInfo,
  ApartmentView,
  Belief,
  BeliefPoint,
  BeliefView,
  Candidate,
  CandidateView,
  Choice,
  Effect,
  End,
  Entity,
  Failure,
  FurnId,
  FurnitureView,
  Goal,
  GoalPred,
  GoalView,
  Guess,
  GuessAt,
  GuessOptions,
  Hand,
  HelpEdge,
  HelperEntry,
  HelperKind,
  HelperOptions,
  HelperSuggestion,
  HelperView,
  LastView,
  LogEntry,
  MainKind,
  ObjId,
  ObjectView,
  OptionSpec,
  Owner,
  ParticleInfo,
  ParticleView,
  Placement,
  PosteriorRow,
  Protocol,
  Question,
  RolloutConfig,
  RoomId,
  RoomView,
  Row,
  SceneView,
  SlotEntry,
  State,
  StepRecord,
  StepRow,
  StepTimes,
  Target,
  TaskInfo,
  TaskType,
  TrialData,
  TrialPlan,
  TrialRow,
  TrialTimes,
  Verdict,
  View,
};

/** One played step as a study keeps it (a step row's two actions and state hash), to play a trial on after a reload. */
export interface PlayedStep {
  main: Action;
  helper: Action;
  hash: string;
}

/** The result of one action in one step: `{Ok: effect}` or `{Err: failure}` (serde's `Result`). */
export type Outcome = StepRecord["outcomes"][number];
/** Why an action failed (the `reason` tag of the Rust `Failure` enum). */
export type FailureReason = Failure["reason"];

/** A reply's view: the main seat's {@link View} (goal included) or the helper seat's {@link HelperView} (none). */
export type AnyView = View | HelperView;

/** What the built-in planner would do next as the main agent: the entity to click and the menu choice there. */
export interface Suggestion {
  entity: Entity;
  choice: Choice;
}
