"""The genotype of a robot: a body genome and a brain genome, whatever their kinds.

A :class:`Genotype` is a value from conception to the store: the body is a tree genome
(:class:`genome.body.BodyGenome`) or a CPPN body genome (:class:`genome.cppn_body.CppnBodyGenome`),
the brain a parameter vector, a CPPN or lookup tables (:data:`genome.brain_genome.BrainGenome`).
Its JSON form is the pair of the two genomes' own JSON texts (:func:`genotype_to_json`), the form
a store keeps in two columns; :func:`genotype_from_json` reads it back.
"""

from __future__ import annotations

from dataclasses import dataclass

from genome.body_encoding import AnyBodyGenome, any_body_from_json, any_body_to_json
from genome.brain_genome import BrainGenome, brain_genome_from_json, brain_genome_to_json


@dataclass(frozen=True, kw_only=True)
class Genotype:
    """A body genome and a brain genome."""

    body: AnyBodyGenome
    brain: BrainGenome


def genotype_to_json(genotype: Genotype) -> tuple[str, str]:
    """The JSON texts of the body genome and of the brain genome."""
    return any_body_to_json(genotype.body), brain_genome_to_json(genotype.brain)


def genotype_from_json(body_json: str, brain_json: str, source: str = "genotype") -> Genotype:
    """Inverse of :func:`genotype_to_json`; GenomeError naming ``source``, the genome and the
    field."""
    return Genotype(
        body=any_body_from_json(body_json, source=f"{source} body"),
        brain=brain_genome_from_json(brain_json, source=f"{source} brain"),
    )


__all__ = ["Genotype", "genotype_from_json", "genotype_to_json"]
