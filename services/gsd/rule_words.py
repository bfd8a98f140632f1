"""The shared vocabulary of the gsd rules: the actions a listener can be told to do (ACT), the openers a
direction may follow (LEAD, LEAD_BUT) and the bare "go ahead" that hands over the turn (BARE_GO).
Text reaching the patterns built from them is already normalised (rules.normalise): lower case,
fillers and restarts dropped. Pure: no I/O."""
from __future__ import annotations

# physical / procedural / treatment actions a listener can be told to do
ACT = (r"(breathe|take|lie|lay|sit|stand|raise|lift|push|pull|squeeze|grip|grab|follow|look|point|open|"
        r"close|shut|bend|straighten|turn|roll|relax|cough|swallow|stick|put|hold|keep|walk|touch|show|"
        r"move|rest|lean|pop|slip|hop|jump|step|cross|spread|make|wiggle|curl|tilt|blow|sniff|press|"
        r"kick|come|drink|eat|avoid|stop|use|apply|rub|wash|remove|undo|pull|lower|extend|flex|rotate|"
        r"tuck|shrug|smile|puff|clench|stretch|squat|tap|cover|stay|drop|let|pinch|pick|place|get|"
        r"try|give|bring|say|stretch|shake|wriggle|spit|inhale|exhale|hop|reach|resist|pee|wee|"
        r"undress|unbutton|book|call|continue|start|increase|reduce|cut|check|measure|wear|sleep|"
        r"chew|gargle|flip|scoot|shuffle|tense|clench|arch|rock|nod|blink|stick|go|"
        # care, treatment and appointments
        r"space|swing|build|change|copy|leave|remember|send|fill|twist|ditch|test|count|repeat|tighten|pat|"
        r"kneel|budge|suck|rinse|uncross|circle|draw|write|arrive|wait|spell|sip|shower|bathe|elevate|ice|"
        r"wrap|soak|dry|clean|massage|pace|jog|swim|cycle|weigh|note|track|log|collect|phone|ring|text|restart|seek|isolate|"
        r"email|contact|visit|attend|return|fast|limit|quit|switch|swap|add|mix|dissolve|crush|spray|insert|"
        r"inject|hum|whistle|read|copy(?! forward)|wiggle|refrain|waggle|splay|abduct|grasp|release|uncurl|bounce|hunch|slump|"
        r"straighten|tip|rise|climb|squeeze|drink|empty|skip|finish|complete|stop|sign|breath|exercise|"
        r"practise|practice|aim|monitor|record|bring|dab|cleanse|moisturise|moisturize|keep|stay|ask|"
        r"show|throw|catch|kneel|roll|keep|treat|set|register|lose|head|seal|whisper|run|screw|slide|fold|stare|"
        r"ease|lock|cup|hug|watch|hang|offer|dress|self-refer|palpate|self-isolate|self isolate|quarantine|dial|seek|grab|perch|resist|bite|upload|isolate|prop|"
        r"face (the|your|me|away|towards|forwards?|down|up|this|that|left|right)|download|squirt|hook|click|unmute|mute|"
        r"pass (the|your|it|this|that)|steer clear|plug|unplug|scroll|zoom|angle|tilt|"
        r"hover|dip|bathe|dab|pump|prime|shake|unscrew|peel|stick|clip|strap|fasten|loosen|reapply|top up|wean|"
        r"taper|titrate|alternate|hand (this|that|these|those|it|them|the)|share (your|the) screen|"
        r"march|shout|poo|refer yourself|label|do (your best|what feels (good|right|comfortable|ok|okay)))")
LEAD = (r"^(?:(?:ok(?:ay)?|alright|all right|right|so|now|and|then|good|great|lovely|perfect|brilliant|"
         r"fine|well|next|first of all|first|firstly|secondly|finally|also|again|just|please|gently|slowly|yeah|yes|"
         r"no|oh|excellent|thank you|thanks|sir|madam|for me|maybe|i would say|i'd say|sort of|kind of|so like|sure|"
         r"for (this|the) (next |last |first )?(bit|part|one|test|movement)|this time|for now|please do|definitely|"
         r"absolutely|straight away|right away|you know|as well|otherwise|basically|additionally|certainly|sure thing|of course|no problem|"
         r"kiddo|buddy|sweetheart|sweetie|darling|mate|champ|my love)[,.!]?\s+)*")
# a direction after "but" or "actually" ("but keep working on it", "actually, don't go"); not for grants:
# "but yeah, you can take them" directs
LEAD_BUT = LEAD.replace("|no problem|", "|no problem|but|actually|")
assert LEAD_BUT != LEAD, "LEAD_BUT: the anchor word left LEAD"
# a bare "go ahead" / "sorry, go ahead" from a clinician hands the patient the turn; "yes, go ahead" grants
BARE_GO = (r"(?!(?:(?:ok(?:ay)?|alright|all right|so|and|sorry|right|now|well|oh|then|please)[,.!]?\s+)*(?:you can )?"
           r"go (?:right )?ahead\b(?:\W+(?:sorry|then|please))*\W*$)")
