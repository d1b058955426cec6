"""The add-on's words in Romanian, for a Blender whose interface language is Romanian.
Blender translates labels itself once they are registered (bpy.app.translations)."""
import bpy

# ("*", English) -> Romanian. Operator and property names, panel labels, the usual messages.
ROMANIAN = {
    "Text": "Text", "Hidden text": "Text ascuns", "Hide the text": "Ascunde textul", "Dialogue": "Dialog",
    "Timing": "Ritm", "Speech rate": "Viteza vorbirii", "Start frame": "Cadrul de început",
    "Face": "Față", "Emotion": "Emoție", "Blinks": "Clipiri", "Seed": "Sămânță", "Model": "Model",
    "Keys": "Chei", "Sparse Bezier": "Bezier rare", "Every frame": "Fiecare cadru",
    "Mapping": "Corespondență", "Detect": "Detectează", "Skip missing keys": "Sari peste cheile lipsă",
    "Generate": "Generează", "Clear": "Șterge", "Preview": "Previzualizare", "RoVis Head": "Capul RoVis",
    "Transparency": "Transparență", "Cut-away": "Secțiune", "Caption": "Subtitrare", "None": "Niciuna",
    "Word": "Cuvânt", "Syllable": "Silabă", "Name": "Nume", "Detail": "Detaliu",
}
translations_dict = {"ro_RO": {("*", en): ro for en, ro in ROMANIAN.items()}}
translations_dict["ro_RO"].update({("Operator", en): ro for en, ro in ROMANIAN.items()})


def register(name):
    bpy.app.translations.register(name, translations_dict)


def unregister(name):
    bpy.app.translations.unregister(name)
